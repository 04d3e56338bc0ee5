"""The monitor's ROS side: reads the stack into a MonitorState and serves it (see server.py).

Inputs (all optional: what is absent is shown as absent, never invented):
    /map (nav_msgs/OccupancyGrid, latched)              -> "map"
    TF map -> base_footprint, map -> current_gaze_target -> "scene" robot, gaze (frames from
                                                           /robot/frames/*)
    ROS4HRI people and groups (PeopleListener)          -> "scene" people, groups
    navigation goal and path (config: nav_goal_topic, nav_path_topic)      -> "scene" goal, path
    /humans/voices/<id>/speech of tracked people        -> "conversation" heard
    /interaction_manager/plans (PlanStatusArray)       -> "planner" available, running, marking
    /interaction_manager/list_plans (service)          -> "planner" each plan's arguments
    /interaction_manager/interaction_state             -> "planner" explanations, newest first;
                                                           "autonomy" autonomous, hold, goals
    /robot/claims (ClaimsListener, /robot/ownership)   -> "ownership" who commands each part
    /interaction_manager/social_state                  -> "scene" people: wants to interact, why
    /dialogue/state (DialogueState)                    -> "conversation" conversations
    /interaction_manager/robot_speech (RobotSpeech)    -> "conversation" robot utterances
    /conversation_gaze/state (std_msgs/String, JSON)   -> "gaze_plan" where the conversation gaze
                                                           planner looks, its priorities, why
    social_perception's outputs per tracked person     -> "perception" the learned willingness,
      (<hri_ns>/persons/<id>/willingness, engagement_value, engagement value and level, addressee,
      learned/engagement_status, addressee: the names     their ages (stale after
      social_perception.ros_estimators.read_topics reads, perception_stale_after_s)
      as the learned estimators do)
The token (reads and overrides): ``config.token``, else the environment's
SPRING_MONITOR_TOKEN (monitor.launch passes its ``token`` argument that way, so that it is not on
the parameter server for every node to read), else a random one. It is never logged through
rospy (that goes to /rosout): the executable prints it on its own terminal.

Overrides call /interaction_manager/start_plan and stop_plan; "start interaction" starts
``interaction_plan`` with ``person_argument``=<person>, "start conversation" starts
``conversation_plan`` likewise (config/monitor.yaml).

The robot's radius comes from the robot description (/robot_description), when it is loaded.
"""

from __future__ import annotations

import math
import os
import secrets
import threading
import time
from pathlib import Path

import rospkg
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
from nav_msgs.msg import Path as PathMsg
from spring_common.robot_model import RobotModel
from spring_common.ros_ownership import ClaimsListener
from spring_common.ros_people import PeopleListener
from spring_common.ros_robot import load_frames
from spring_common.ros_tf import TF_ERRORS, yaw_of
from std_msgs.msg import Float32, String

from hri_msgs.msg import EngagementLevel
from interaction_manager.monitor.config import MonitorConfig
from interaction_manager.monitor.overrides import OverrideError, Overrides
from interaction_manager.monitor.perception import LearnedPerception, unavailable_view
from interaction_manager.monitor.planner import (
    ExplanationLog,
    conversation_view,
    parse_argument_spec,
    planner_view,
)
from interaction_manager.monitor.server import MonitorServer
from interaction_manager.monitor.state import MonitorState
from interaction_manager.monitor.views import (
    autonomy_view,
    gaze_plan_view,
    map_view,
    ownership_view,
    push_newest,
    scene_view,
)
from interaction_manager.petri import load_library
from spring_nvb_msgs.msg import (
    Addressee,
    DialogueState,
    InteractionState,
    PlanStatusArray,
    RobotSpeech,
    SocialState,
    Willingness,
)
from spring_nvb_msgs.srv import ListPlans, StartPlan, StopPlan


def package_path() -> Path:
    return Path(rospkg.RosPack().get_path("interaction_manager"))


def _status_dict(s) -> dict:  # noqa: ANN001 - spring_nvb_msgs/PlanStatus
    return {
        "name": s.name,
        "description": s.description,
        "state": s.state,
        "message": s.message,
        "explanation": s.explanation,
        "arguments": list(s.arguments),
        "marked_places": list(s.marked_places),
        "tokens": list(s.tokens),
        "tasks": [_task_dict(t) for t in s.tasks],
        "missing_capabilities": list(s.missing_capabilities),
        "started": s.started.to_sec(),
    }


def learned_topics() -> tuple[dict[str, str] | None, str]:
    """social_perception's output topics by key, with ``<id>`` for the person, named where its
    learned estimators read them (``ros_estimators.read_topics``, ``estimators.person_topic``:
    one source), or (None, why) without social_perception."""
    try:
        from social_perception.estimators import person_topic
        from social_perception.ros_estimators import read_topics
    except ImportError as err:  # the package is optional: the page says why nothing shows
        return None, f"social_perception is not installed ({err})"
    topics = read_topics()
    return {key: person_topic(topics, "<id>", key) for key in (
        "willingness_topic", "engagement_value_topic", "engagement_level_topic",
        "addressee_topic")}, ""


def _task_dict(t) -> dict:  # noqa: ANN001 - spring_nvb_msgs/TaskState
    return {
        "plan": t.plan,
        "request_id": t.request_id,
        "kind": t.kind,
        "target": t.target,
        "explanation": t.explanation,
    }


class MonitorNode:
    """Owns the subscribers, the scene timer and the HTTP server of the monitor."""

    def __init__(self, config: MonitorConfig) -> None:
        if not config.token:
            token = os.environ.get("SPRING_MONITOR_TOKEN", "") or secrets.token_urlsafe(12)
            config = MonitorConfig(**{**config.__dict__, "token": token})
        self.config = config
        self.frames = load_frames()
        self.state = MonitorState()
        self.overrides = Overrides(self.state, max_log=config.max_overrides)
        self.overrides.set_handler("start_plan", lambda a: self._start(a["plan"], a["args"]))
        self.overrides.set_handler("stop_plan", self._stop)
        self.overrides.set_handler(
            "start_interaction",
            lambda a: self._start(config.interaction_plan, {config.person_argument: a["person"]}),
        )
        self.overrides.set_handler(
            "start_conversation",
            lambda a: self._start(config.conversation_plan, {config.person_argument: a["person"]}),
        )
        # bind first: a busy port fails before anything subscribes (OSError)
        self.server = MonitorServer(
            config, self.state, self.overrides, package_path() / "web", log=rospy.loginfo
        )
        self._lock = threading.Lock()
        self._statuses: list[dict] = []
        self._statuses_at = -math.inf  # monotonic time of the last PlanStatusArray
        self._specs: dict[str, dict] = {}
        self._specs_tried_at = -math.inf
        self._places = self._load_places()
        self._explanations = ExplanationLog(config.max_explanations)
        self._social: dict[str, dict] = {}
        self._robot_said: list[dict] = []
        self._goal: tuple[float, float, float] | None = None
        self._path: list[tuple[float, float]] = []
        self._robot_radius_m: float | None = None
        self.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(10.0))
        self._tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.people = PeopleListener(self.tf_buffer, reference_frame=self.frames.map)
        self.people.on_speech(self._on_heard)
        self._perception_subs: dict[str, list[rospy.Subscriber]] = {}
        self.learned_topics, why = learned_topics()
        self.perception: LearnedPerception | None = None
        if self.learned_topics is None:
            rospy.logwarn(f"monitor: no learned perception view: {why}")
            self.state.set("perception", unavailable_view(why, config.perception_stale_after_s))
        else:
            self.perception = LearnedPerception(
                config.perception_stale_after_s,
                source=", ".join(self.learned_topics.values()))
        self.claims: ClaimsListener | None = None
        try:
            self.claims = ClaimsListener(on_change=self._publish_ownership)
        except (ValueError, TypeError) as err:  # /robot/ownership missing or malformed
            rospy.logwarn(f"monitor: no part ownership table: {err}")
            self.state.set("ownership", ownership_view([], [], str(err)))
        self._publish_ownership()
        self._subs = [
            rospy.Subscriber("/map", OccupancyGrid, self._on_map, queue_size=1),
            rospy.Subscriber(config.nav_goal_topic, PoseStamped, self._on_goal, queue_size=1),
            rospy.Subscriber(config.nav_path_topic, PathMsg, self._on_path, queue_size=1),
            rospy.Subscriber(
                "/interaction_manager/plans", PlanStatusArray, self._on_plans, queue_size=1
            ),
            rospy.Subscriber(
                "/interaction_manager/interaction_state",
                InteractionState,
                self._on_interaction_state,
                queue_size=10,
            ),
            rospy.Subscriber(
                "/interaction_manager/social_state", SocialState, self._on_social, queue_size=1
            ),
            rospy.Subscriber("/dialogue/state", DialogueState, self._on_dialogue, queue_size=1),
            rospy.Subscriber(
                "/interaction_manager/robot_speech",
                RobotSpeech,
                self._on_robot_speech,
                queue_size=10,
            ),
            rospy.Subscriber("/conversation_gaze/state", String, self._on_gaze_plan, queue_size=1),
        ]
        self.server.start()
        self._timer = rospy.Timer(rospy.Duration(1.0 / config.scene_rate_hz), self._on_scene_timer)

    @property
    def url(self) -> str:
        return self.server.url

    def close(self) -> None:
        self._timer.shutdown()
        for s in self._subs:
            s.unregister()
        self.people.close()
        for pid in list(self._perception_subs):
            self._drop_perception(pid)
        self.server.stop()

    # ---- inputs ------------------------------------------------------------------------------
    def _on_map(self, msg: OccupancyGrid) -> None:
        info = msg.info
        try:
            view = map_view(
                info.width,
                info.height,
                info.resolution,
                (info.origin.position.x, info.origin.position.y, yaw_of(info.origin.orientation)),
                msg.data,
            )
        except ValueError as err:
            rospy.logwarn_throttle(10.0, f"monitor: ignored a malformed /map: {err}")
            return
        self.state.set("map", view)

    def _on_goal(self, msg: PoseStamped) -> None:
        p = msg.pose.position
        with self._lock:
            self._goal = (p.x, p.y, yaw_of(msg.pose.orientation))

    def _on_path(self, msg: PathMsg) -> None:
        with self._lock:
            self._path = [(ps.pose.position.x, ps.pose.position.y) for ps in msg.poses]
            if not msg.poses:
                self._goal = None

    def _on_heard(self, person_id: str, text: str) -> None:
        item = {"time": round(time.time(), 3), "person": person_id, "text": text}
        self.state.update(
            "conversation",
            lambda c: {**c, "heard": push_newest(c["heard"], item, self.config.max_utterances)},
        )

    # ---- planner and conversation ------------------------------------------------------------
    def _load_places(self) -> dict[str, list[str]]:
        """Every plan's places (to show the empty ones too); {} if the plans cannot be read."""
        folder = self.config.plans_dir or str(package_path() / "plans")
        try:
            return {name: list(net.places) for name, net in load_library(folder).items()}
        except Exception as err:  # only the display of empty places is lost
            rospy.logwarn(
                f"monitor: cannot read the plans in {folder} ({err}); "
                "running plans show their marked places only"
            )
            return {}

    def _on_plans(self, msg: PlanStatusArray) -> None:
        with self._lock:
            self._statuses = [_status_dict(s) for s in msg.plans]
            self._statuses_at = time.monotonic()
        self._publish_planner()

    def _publish_ownership(self) -> None:
        """On every claim change (a ROS thread) and each scene tick (a claim expires)."""
        claims = getattr(self, "claims", None)  # a latched claim can come before it is set
        if claims is None:
            return
        self.state.set("ownership", ownership_view(claims.owners(), claims.claims()))

    def _on_interaction_state(self, msg: InteractionState) -> None:
        self.state.set(
            "autonomy",
            autonomy_view(
                msg.autonomous, list(msg.external_goals), msg.hold_remaining_s, msg.hold_reason
            ),
        )
        with self._lock:
            changed = self._explanations.add(
                time.time(), msg.summary, [_task_dict(t) for t in msg.tasks]
            )
        if changed:
            self._publish_planner()

    def _publish_planner(self) -> None:
        with self._lock:
            connected = time.monotonic() - self._statuses_at < self.config.manager_timeout_s
            view = planner_view(
                self._statuses, self._specs, self._places, self._explanations.items, connected
            )
        self.state.set("planner", view)

    def _refresh_specs(self) -> None:
        """Asks list_plans for the plans' arguments when a plan has none known yet."""
        with self._lock:
            unknown = {s["name"] for s in self._statuses} - set(self._specs)
        if not unknown or time.monotonic() - self._specs_tried_at < 5.0:
            return
        self._specs_tried_at = time.monotonic()
        try:
            rospy.wait_for_service("/interaction_manager/list_plans", timeout=0.5)
            r = rospy.ServiceProxy("/interaction_manager/list_plans", ListPlans)()
        except (rospy.ROSException, rospy.ServiceException) as err:
            rospy.logwarn_throttle(30.0, f"monitor: list_plans failed: {err}")
            return
        with self._lock:
            self._specs = {
                n: parse_argument_spec(a) for n, a in zip(r.names, r.arguments, strict=False)
            }
        self._publish_planner()

    def _call(self, service: str, srv_type, *args):  # noqa: ANN001, ANN202
        try:
            rospy.wait_for_service(service, timeout=self.config.call_timeout_s)
        except rospy.ROSException as err:
            raise OverrideError(
                f"{service} is not available (is the interaction manager running?)", 503
            ) from err
        try:
            r = rospy.ServiceProxy(service, srv_type)(*args)
        except rospy.ServiceException as err:
            raise OverrideError(f"{service} failed: {err}", 502) from err
        if not r.success:
            raise OverrideError(f"refused by the interaction manager: {r.message}", 409)
        return r

    def _start(self, plan: str, args: dict[str, str]) -> str:
        r = self._call(
            "/interaction_manager/start_plan",
            StartPlan,
            plan,
            [f"{k}={v}" for k, v in args.items()],
        )
        return r.message or f"plan {plan} started"

    def _stop(self, args: dict) -> str:
        r = self._call("/interaction_manager/stop_plan", StopPlan, args["plan"])
        return r.message or f"plan {args['plan']} stopped"

    def _on_social(self, msg: SocialState) -> None:
        social = {
            p.id: {
                "wants_to_interact": bool(p.wants_to_interact),
                "reason": p.reason,
                "distance": p.distance,
            }
            for p in msg.persons
        }
        with self._lock:
            self._social = social

    def _on_dialogue(self, msg: DialogueState) -> None:
        conversations = [
            {
                "id": c.id,
                "active": c.active,
                "participants": list(c.participants),
                "utterances": [
                    {
                        "stamp": u.stamp.to_sec(),
                        "speaker": u.speaker,
                        "text": u.text,
                        "intent": u.intent,
                    }
                    for u in c.utterances
                ],
            }
            for c in msg.conversations
        ]
        view = conversation_view(conversations, self.config.max_utterances)
        self.state.update("conversation", lambda c: {**c, "conversations": view, "connected": True})

    def _on_gaze_plan(self, msg: String) -> None:
        self.state.set("gaze_plan", gaze_plan_view(msg.data))

    def _on_robot_speech(self, msg: RobotSpeech) -> None:
        item = {"time": round(time.time(), 3), "text": msg.text, "to": msg.addressee}
        self.state.update(
            "conversation",
            lambda c: {
                **c,
                "robot_utterances": push_newest(
                    c["robot_utterances"], item, self.config.max_utterances
                ),
            },
        )

    # ---- learned perception ------------------------------------------------------------------
    def _follow_perception(self, tracked: list[str]) -> None:
        """Subscribes to each tracked person's learned outputs, drops those who left."""
        if self.perception is None:
            return
        for pid in [p for p in self._perception_subs if p not in tracked]:
            self._drop_perception(pid)
        self.perception.track(tracked)
        inputs = {"willingness_topic": (Willingness, self._on_willingness),
                  "engagement_value_topic": (Float32, self._on_engagement_value),
                  "engagement_level_topic": (EngagementLevel, self._on_engagement_level),
                  "addressee_topic": (Addressee, self._on_addressee)}
        for pid in tracked:
            if pid not in self._perception_subs:
                self._perception_subs[pid] = [
                    rospy.Subscriber(self.learned_topics[key].replace("<id>", pid), cls, on,
                                     callback_args=pid, queue_size=2)
                    for key, (cls, on) in inputs.items()]

    def _drop_perception(self, pid: str) -> None:
        for sub in self._perception_subs.pop(pid, []):
            sub.unregister()

    def _on_willingness(self, msg: Willingness, pid: str) -> None:
        self.perception.put_willingness(
            pid, time.monotonic(), msg.action, list(msg.probabilities), msg.person_id
        )

    def _on_engagement_value(self, msg: Float32, pid: str) -> None:
        self.perception.put_engagement_value(pid, time.monotonic(), msg.data)

    def _on_engagement_level(self, msg: EngagementLevel, pid: str) -> None:
        self.perception.put_engagement_level(pid, time.monotonic(), msg.level)

    def _on_addressee(self, msg: Addressee, pid: str) -> None:
        self.perception.put_addressee(
            pid, time.monotonic(), msg.addressee, list(msg.probabilities), msg.person_id
        )

    # ---- scene -------------------------------------------------------------------------------
    def _lookup(self, child: str) -> tuple[object | None, str]:
        """The transform map -> child if fresh, else (None, why)."""
        try:
            tf = self.tf_buffer.lookup_transform(self.frames.map, child, rospy.Time(0))
        except TF_ERRORS as err:
            return None, f"no transform {self.frames.map} -> {child} ({type(err).__name__})"
        age = (rospy.Time.now() - tf.header.stamp).to_sec()
        if tf.header.stamp.to_sec() > 0 and age > self.config.stale_after_s:
            return None, f"transform {self.frames.map} -> {child} is {age:.1f} s old"
        return tf.transform, ""

    def _robot_radius(self) -> float | None:
        if self._robot_radius_m is None and rospy.has_param("/robot_description"):
            try:
                model = RobotModel.from_urdf(rospy.get_param("/robot_description"))
                self._robot_radius_m = model.base_radius_m
            except Exception as err:  # a bad description: draw the default marker
                rospy.logwarn_throttle(30.0, f"monitor: robot description unusable: {err}")
        return self._robot_radius_m

    def _on_scene_timer(self, _event) -> None:
        errors = []
        robot = gaze = None
        tf, why = self._lookup(self.frames.base)
        if tf is None:
            errors.append(why)
        else:
            robot = (tf.translation.x, tf.translation.y, yaw_of(tf.rotation))
        tf, why = self._lookup(self.frames.gaze_target)
        if tf is not None:
            gaze = (tf.translation.x, tf.translation.y, tf.translation.z)
        with self._lock:
            goal, path, social = self._goal, list(self._path), dict(self._social)
        persons = self.people.persons()
        if self.perception is not None:
            self._follow_perception(self.people.tracked_ids())
            self.state.set(
                "perception",
                self.perception.view(
                    time.monotonic(), speaking=[p.id for p in persons.values() if p.speaking]
                ),
            )
        self.state.set(
            "scene",
            scene_view(
                robot,
                self._robot_radius(),
                gaze,
                persons.values(),
                self.people.groups(),
                goal=goal,
                path=path,
                errors=errors,
                frame=self.frames.map,
                social=social,
            ),
        )
        self._publish_planner()  # "connected" goes false when the manager stops publishing
        self._publish_ownership()  # a claim its node no longer renews expires
        self._refresh_specs()
