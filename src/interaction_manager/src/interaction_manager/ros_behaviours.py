"""The behaviour controller interface, ROS side: action clients and the ``say`` behaviour.

One ``actionlib.ActionClient`` per server (``/behaviour/navigate``, ``/behaviour/look_at``,
``/behaviour/gesture``): unlike the simple client it tracks several goals at once, so two plans
may each have a goal on a server (the server decides which one runs). A missing server is
reported by ``missing()`` and the plan sees the ``unavailable`` outcome with the server's name;
a server that disappears while a goal runs ends that goal as ``failed`` (checked by ``poll``).
Cancelling a navigation goal also publishes one zero twist on ``stop_topic``, so that the robot
stops even if the server is gone.

Other clients: each server's ``<server>/status`` feeds :class:`interaction_manager.external.
ExternalGoals`. A goal of another client wins: the server preempts the manager's goal, whose plan
sees ``preempted`` with "overridden by another client of <server>"; while that goal runs, a new
goal of the manager for the same server is not sent and ends the same way at once.

``say``: publishes ``spring_nvb_msgs/RobotSpeech`` (text, addressee, WAV path, duration) on
``speech_topic`` after synthesising the text with espeak-ng into ``wav_dir``; the action lasts
the utterance's duration (the robot is speaking), then succeeds. With co-speech gestures (the
default where ``co_speech_server`` runs; a plan asks for none with ``gestures: false``) the WAV
goes to ``/behaviour/co_speech`` as its ``wav_path``: RobotSpeech is published when that server
starts the speech (its first feedback with progress > 0, after the gesture's approach), and the
action ends when the co-speech goal ends, so speech and gestures start and end together. A
co-speech goal that fails before the speech starts falls back to the speech alone; one that ends
early while speaking lets the speech run its time.

``gaze``: calls the conversation gaze planner's ``enable`` service (std_srvs/SetBool,
``conversation_gaze_service``): ``mode: conversation`` switches it on, ``off`` off; the action
succeeds with the service's answer, fails if the call fails, and is ``unavailable`` while the
service is not there. With ``hold: true`` it switches the planner on and runs until cancelled
(its plan ends, or a transition cancels it); then, once no other hold runs, it switches the
planner off: a plan stopped mid-conversation leaves no planner driving the gaze.
Iconic gestures: ``say`` asks the gesture selector (``behaviours/gesture_selection``:
``gesture_generation.selectors``, ``offline`` by default, or a language model, or ``none``) for
the gesture that goes with the text, given a short context (the plan's ``context``, the last
utterances of the tracked dialogue and the robot's previous ones), and sends it to
``/behaviour/gesture`` at the time of its word (``lead_s`` early, for its approach), counted
from the speech's start; a pointing gesture aims at the place the text names. The gesture server
lets it preempt the co-speech motion, which resumes after it. A plan asks for none with
``iconic: false`` (or ``gestures: false``: no gestures at all). The selector loads in the
background at start (the sentence encoder, about 10 s); a ``say`` before that, or a selection
that fails, has no iconic gesture and says why.
"""

from __future__ import annotations

import math
import os
import threading
import time
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import actionlib
import rosgraph
import rospy
from actionlib_msgs.msg import GoalStatus, GoalStatusArray
from geometry_msgs.msg import Pose2D, Twist
from gesture_generation.ros_encoder import encoder_for
from gesture_generation.selection import pointing_side
from gesture_generation.selectors import SelectorConfig, build_selector
from spring_common.people import wrap_angle
from std_srvs.srv import SetBool

from interaction_manager.actions import ACTION_KINDS, ActionOutcome, ActionRequest
from interaction_manager.behaviours import (
    BehaviourError,
    gaze_hold,
    gaze_mode,
    goal_fields,
    outcome_of,
    synthesize,
)
from interaction_manager.dialogue import recent_texts
from interaction_manager.external import ExternalGoals
from spring_nvb_msgs.msg import (
    CoSpeechAction,
    CoSpeechGoal,
    GestureAction,
    GestureGoal,
    LookAtAction,
    LookAtGoal,
    NavigateAction,
    NavigateGoal,
    RobotSpeech,
)


@dataclass(frozen=True)
class BehaviourConfig:
    """ROS names and tunables of the behaviour controller (config/interaction_manager.yaml)."""

    navigate_server: str = "/behaviour/navigate"
    look_at_server: str = "/behaviour/look_at"
    gesture_server: str = "/behaviour/gesture"
    speech_topic: str = "/interaction_manager/robot_speech"
    stop_topic: str = "nav_vel"
    wav_dir: str = "/tmp/interaction_manager_speech"
    voice: str = "en"
    words_per_minute: int = 160
    co_speech_server: str = "/behaviour/co_speech"
    co_speech_style: int = 0
    co_speech_node: str = "/co_speech_server"
    conversation_gaze_service: str = "/conversation_gaze/enable"
    service_timeout_s: float = 2.0
    result_grace_s: float = 3.0
    gesture_selection: Mapping[str, Any] = field(default_factory=dict)

    def selector(self) -> SelectorConfig:
        """The iconic gestures' selector configuration (gesture_generation.selectors)."""
        return SelectorConfig.from_params(self.gesture_selection)

    def delegates(self) -> tuple[str, ...]:
        """Nodes whose behaviour goals are the manager's own (the co-speech server's)."""
        return (self.co_speech_node,) if self.co_speech_server and self.co_speech_node else ()

    def __post_init__(self) -> None:
        if not 80 <= self.words_per_minute <= 450:
            raise ValueError(
                f"behaviours.words_per_minute: {self.words_per_minute!r} not in 80..450"
            )
        try:
            self.selector()
        except ValueError as err:
            raise ValueError(f"behaviours.{err}") from None


def _flag(value: Any) -> bool:
    """A plan's boolean parameter (rendered plans may pass "false")."""
    return value not in (False, "false", "False", 0, "0")


_KINDS = {
    "navigate": (NavigateAction, NavigateGoal),
    "look_at": (LookAtAction, LookAtGoal),
    "gesture": (GestureAction, GestureGoal),
}


def _goal(kind: str, fields: dict[str, Any]) -> Any:
    goal = _KINDS[kind][1]()
    for name, value in fields.items():
        if name == "pose":
            goal.pose = Pose2D(*value)
        elif name == "point":
            goal.point.point.x, goal.point.point.y, goal.point.point.z = value
        elif name == "frame_id":
            if kind == "navigate":
                goal.frame_id = value
            else:
                goal.point.header.frame_id = value
        else:
            setattr(goal, name, value)
    return goal


class BehaviourController:
    """Implements interaction_manager.manager.BehaviourPort over actionlib."""

    def __init__(self, config: BehaviourConfig, places: dict[str, Any],
                 external: ExternalGoals | None = None,
                 robot_pose: Callable[[], Mapping[str, float]] | None = None,
                 dialogue_history: Callable[[], Sequence[Mapping[str, Any]]] | None = None,
                 ) -> None:
        self.config = config
        self.robot_pose = robot_pose  # {x, y, theta} in the map ({} unknown): a pointing side
        self.dialogue_history = dialogue_history  # the tracked utterances: the gesture's context
        self.places = places
        self.external = external or ExternalGoals(rospy.get_name())
        self._lock = threading.RLock()
        servers = {"navigate": config.navigate_server, "look_at": config.look_at_server,
                   "gesture": config.gesture_server}  # fmt: skip
        self._servers = servers
        self._clients = {k: actionlib.ActionClient(ns, _KINDS[k][0]) for k, ns in servers.items()}
        self._capability = {ns: k for k, ns in servers.items()}
        self._goals: dict[str, tuple[str, Any, Callable[[ActionOutcome], None]]] = {}
        self._speech: dict[str, rospy.Timer] = {}
        self._co_speech = (
            actionlib.ActionClient(config.co_speech_server, CoSpeechAction)
            if config.co_speech_server
            else None
        )
        self._co_speech_goals: dict[str, Any] = {}
        self._selection = config.selector()
        self._selector: Any = None
        self._selector_state = "none" if self._selection.selector == "none" else "loading"
        self._recent: deque[str] = deque(maxlen=self._selection.context_turns)
        self._iconic: dict[str, Any] = {}  # request id -> its gesture's timer, then goal handle
        self._iconic_note: dict[str, str] = {}
        self._speech_started: dict[str, float] = {}
        self._gaze_holds: set[str] = set()  # running ``gaze`` holds (request ids)
        rospy.set_param("~gesture_selector", self._selector_state)  # "ready" once loaded
        if self._selection.selector != "none":
            threading.Thread(target=self._load_selector, daemon=True).start()
        self._speech_pub = rospy.Publisher(config.speech_topic, RobotSpeech, queue_size=10)
        self._stop_pub = (
            rospy.Publisher(config.stop_topic, Twist, queue_size=1) if config.stop_topic else None
        )
        self._count = 0
        self._available: dict[str, bool] = {}
        self._gaze_why = "not looked up yet"  # why the gaze capability is missing ("" = there)
        self._polled_at = -1e9
        self._result_wait: dict[str, float] = {}  # request id -> since when its result is due
        self._status_subs = [
            rospy.Subscriber(f"{ns}/status", GoalStatusArray,
                             lambda msg, ns=ns: self._on_status(ns, msg), queue_size=5)
            for ns in servers.values()
        ]

    def _on_status(self, server: str, msg: GoalStatusArray) -> None:
        statuses = [(s.goal_id.id, s.status) for s in msg.status_list]
        with self._lock:
            new = self.external.update(server, statuses, rospy.get_time())
        for goal_id in new:
            rospy.loginfo("interaction_manager: %s has a goal of another client (%s): it wins "
                          "over the manager's goals there", server, goal_id)

    def autonomy(self, now: float, autonomous: bool) -> tuple[dict[str, Any], bool]:
        """The ``autonomy`` fact, and whether a hold has just ended (see ExternalGoals)."""
        with self._lock:
            return self.external.facts(now, autonomous), self.external.hold_ended(now)

    def overridden(self, kind: str) -> str:
        """Why a goal of the manager on this server gives way ("" when nothing runs there)."""
        server = self._servers[kind]
        with self._lock:
            others = self.external.running(server)
        if not others:
            return ""
        return f"overridden by another client of {server} ({'; '.join(others)})"

    # -- BehaviourPort ----------------------------------------------------------------------
    def missing(self, capability: str) -> str:
        if capability == "say":
            return ""
        if capability == ACTION_KINDS["gaze"].capability:
            if not self._gaze_why:  # cached by poll(); re-checked while missing
                return ""
            self._gaze_why = self._gaze_missing()
            return self._gaze_why
        kind = self._capability.get(capability)
        if kind is None:
            return f"unknown capability {capability!r}"
        if not self._available.get(kind):  # cached by poll(); re-checked in case it just started
            self._available[kind] = self._connected(kind)
        if not self._available[kind]:
            return f"capability {kind} is missing: no action server on {capability}"
        return ""

    def connect(self, timeout_s: float) -> list[str]:
        """Wait, at most ``timeout_s`` in all, for the action servers the master already knows
        (their ``status`` topic has a publisher), so that a plan started as soon as the manager
        is up finds them connected; a server not registered is not waited for. Returns the
        servers still not connected."""
        published = {t for t, _ in rosgraph.Master(rospy.get_name()).getPublishedTopics("/")}
        clients = {ns: self._clients[k] for k, ns in self._servers.items()}
        if self._co_speech is not None:
            clients[self.config.co_speech_server] = self._co_speech
        deadline = time.monotonic() + timeout_s
        waiting = []
        for ns, client in clients.items():
            if f"{ns}/status" not in published:
                continue
            left = max(deadline - time.monotonic(), 1e-6)
            if not client.wait_for_server(rospy.Duration.from_sec(left)):
                waiting.append(ns)
        with self._lock:
            self._available = {k: self._connected(k) for k in self._clients}
        return waiting

    def _connected(self, kind: str) -> bool:
        """Whether the server is there now: one look, no waiting (callers hold the manager's
        lock; waiting for an absent server here stalled the social state and the services)."""
        return bool(self._clients[kind].wait_for_server(rospy.Duration.from_sec(1e-6)))

    def start(self, request: ActionRequest, done: Callable[[ActionOutcome], None]) -> None:
        if request.kind == "say":
            threading.Thread(target=self._say, args=(request, done), daemon=True).start()
            return
        if request.kind == "gaze":
            threading.Thread(target=self._gaze, args=(request, done), daemon=True).start()
            return
        try:
            goal = _goal(request.kind, goal_fields(request.kind, request.params, self.places))
        except BehaviourError as err:
            done(ActionOutcome("invalid", str(err)))
            return
        kind = request.kind
        overridden = self.overridden(kind)
        if overridden:  # the other client's goal keeps the server: ours is not sent
            done(ActionOutcome("preempted", overridden))
            return

        def transition(gh: actionlib.ClientGoalHandle) -> None:
            if gh.get_comm_state() != actionlib.CommState.DONE:
                return
            with self._lock:
                entry = self._goals.pop(request.request_id, None)
            if entry is not None:
                entry[2](self._outcome(kind, gh, request.request_id))

        with self._lock:  # the transition callback waits for it: the goal is stored first
            gh = self._clients[kind].send_goal(goal, transition_cb=transition)
            # stored even if already DONE: a server that ends the goal at once (the robot stands
            # at the person already) has its result in before send_goal returns, and the
            # callback, waiting for the lock, pops the goal; not stored, its outcome was lost
            self._goals[request.request_id] = (kind, gh, done)

    def cancel(self, request_id: str) -> None:
        with self._lock:
            entry = self._goals.pop(request_id, None)
            timer = self._speech.pop(request_id, None)
            co_speech = self._co_speech_goals.pop(request_id, None)
            iconic = self._iconic.pop(request_id, None)
            self._iconic_note.pop(request_id, None)
            self._speech_started.pop(request_id, None)
            released = request_id in self._gaze_holds
            self._gaze_holds.discard(request_id)
            last_hold = released and not self._gaze_holds
        if last_hold:  # not under the manager's lock: the call may wait for the service
            threading.Thread(target=self._switch_gaze, args=(False,), daemon=True).start()
        if co_speech is not None:
            co_speech.cancel()
        if isinstance(iconic, rospy.Timer):
            iconic.shutdown()
        elif iconic is not None:
            iconic.cancel()
        if timer is not None:
            timer.shutdown()
        if entry is not None:
            kind, gh, _ = entry
            gh.cancel()
            if kind == "navigate" and self._stop_pub is not None:
                self._stop_pub.publish(Twist())  # stop the base even if the server is gone

    def poll(self, now: float) -> None:
        """Refresh which servers are there (every second); end the goals of servers that went
        away (their goal handles would never finish), and those whose result is lost.

        A result published before this client's result subscription is connected never comes
        (actionlib's connection race). The server's status still says how the goal ended; after
        ``result_grace_s`` in that state the goal ends with it. (The kill test's restarted
        manager, first blamed on this race, lost its outcome in `start`, since fixed.)"""
        if now - self._polled_at < 1.0:
            return
        self._polled_at = now
        with self._lock:
            self._available = {k: self._connected(k) for k in self._clients}
            self._gaze_why = self._gaze_missing()
            lost = [(rid, e) for rid, e in self._goals.items() if not self._available[e[0]]]
            for rid, _ in lost:
                del self._goals[rid]
            waiting = {rid for rid, e in self._goals.items()
                       if e[1].get_comm_state() == actionlib.CommState.WAITING_FOR_RESULT}
            self._result_wait = {rid: self._result_wait.get(rid, now) for rid in waiting}
            # the next poll rebuilds _result_wait from the goals still waiting
            no_result = [(rid, self._goals.pop(rid)) for rid, since in self._result_wait.items()
                         if now - since >= self.config.result_grace_s]
        for _, (kind, _, done) in lost:
            done(ActionOutcome("failed", f"the {kind} server {self._servers[kind]} went away"))
        for rid, (kind, gh, done) in no_result:
            done(self._outcome(kind, gh, rid))

    def shutdown(self) -> None:
        rids = list(self._goals) + list(self._speech) + list(self._co_speech_goals)
        for rid in rids + list(self._iconic) + list(self._gaze_holds):
            self.cancel(rid)

    # -- internals ----------------------------------------------------------------------------
    def _preempted_by(self, kind: str, request_id: str) -> str:
        """Who preempted a goal the manager did not cancel (a cancel drops it from _goals)."""
        with self._lock:
            ours = [rid for rid, e in self._goals.items() if e[0] == kind and rid != request_id]
        if ours and not self.overridden(kind):
            return f"preempted by the manager's own goal {ours[-1]} on {self._servers[kind]}"
        return self.overridden(kind) or f"overridden by another client of {self._servers[kind]}"

    def _outcome(self, kind: str, gh: actionlib.ClientGoalHandle, request_id: str
                 ) -> ActionOutcome:
        status, text = gh.get_goal_status(), gh.get_goal_status_text()
        result = gh.get_result()
        if status in (GoalStatus.PREEMPTED, GoalStatus.RECALLED):
            why = self._preempted_by(kind, request_id)
            return ActionOutcome("preempted", f"{why}: {text}" if text else why)
        if status == GoalStatus.REJECTED:
            return ActionOutcome("invalid", f"goal rejected: {text}" if text else "goal rejected")
        if result is None and status == GoalStatus.SUCCEEDED:  # the result was lost (poll)
            return ActionOutcome("succeeded", f"{text} (its status said so; no result came)")
        if result is None:
            return ActionOutcome(
                "failed", f"{kind} ended (goal status {status}) without a result: {text}"
            )
        code = result.error_code if kind == "gesture" else result.status
        return outcome_of(kind, code, result.message or text)

    def _say(self, request: ActionRequest, done: Callable[[ActionOutcome], None]) -> None:
        text = str(request.params.get("text", ""))
        to = str(request.params.get("to", "") or "")
        with self._lock:
            self._count += 1
            n = self._count
        # the pid too: two managers (two stacks, two rostests) may share a wav_dir
        path = Path(self.config.wav_dir) / f"say_{os.getpid()}_{int(time.time())}_{n}.wav"
        try:
            duration = synthesize(text, path, self.config.voice, self.config.words_per_minute)
        except BehaviourError as err:
            self._speech_pub.publish(
                RobotSpeech(text=text, addressee=to, wav_path="", duration=0.0)
            )
            done(ActionOutcome("failed", str(err)))
            return
        msg = RobotSpeech(text=text, addressee=to, wav_path=str(path), duration=duration)
        gestures = _flag(request.params.get("gestures", True))
        if gestures and _flag(request.params.get("iconic", True)):
            heard = (recent_texts(self.dialogue_history(), self._selection.context_turns)
                     if self.dialogue_history is not None else [])  # fmt: skip
            with self._lock:
                context = heard + [t for t in self._recent if t not in heard]
                self._iconic[request.request_id] = None  # being chosen
            # before the co-speech goal: on a small computer the two would slow each other down
            # (a wave chosen in parallel came 3 s late here), one after the other each is quick
            self._choose(request, msg, context)
        self._recent.append(text)
        if gestures and self._co_speech_ready():
            self._say_with_gestures(request, done, msg)
        else:
            self._speak(request, done, msg, duration)

    def _speak(self, request: ActionRequest, done: Callable[[ActionOutcome], None],
               msg: RobotSpeech, remaining_s: float, note: str = "", publish: bool = True) -> None:
        """The speech alone: RobotSpeech now (unless already), success after ``remaining_s``."""
        if publish:
            msg.header.stamp = rospy.Time.now()
            self._speech_pub.publish(msg)
            self._start_iconic(request.request_id)

        def finished(_event: Any) -> None:
            with self._lock:
                still = self._speech.pop(request.request_id, None)
            if still is not None:
                said = f"said {msg.text!r} ({msg.duration:.1f} s){note}"
                done(ActionOutcome("succeeded", said + self._iconic_done(request.request_id)))

        with self._lock:
            self._speech[request.request_id] = rospy.Timer(
                rospy.Duration(max(remaining_s, 0.01)), finished, oneshot=True
            )

    def _co_speech_ready(self) -> bool:
        return self._co_speech is not None and bool(
            self._co_speech.wait_for_server(rospy.Duration.from_sec(1e-6))
        )

    def _say_with_gestures(self, request: ActionRequest, done: Callable[[ActionOutcome], None],
                           msg: RobotSpeech) -> None:
        """The WAV to /behaviour/co_speech; RobotSpeech when it starts the speech."""
        rid = request.request_id
        started: list[float] = []

        def feedback(_gh: Any, fb: Any) -> None:
            if fb.progress > 0.0 and not started:
                started.append(rospy.get_time())
                msg.header.stamp = rospy.Time.now()
                self._speech_pub.publish(msg)
                self._start_iconic(rid)

        def transition(gh: actionlib.ClientGoalHandle) -> None:
            if gh.get_comm_state() != actionlib.CommState.DONE:
                return
            with self._lock:
                ours = self._co_speech_goals.pop(rid, None)
            if ours is None:  # cancelled by the manager
                return
            status, result = gh.get_goal_status(), gh.get_result()
            if status == GoalStatus.SUCCEEDED:
                said = f"said {msg.text!r} ({msg.duration:.1f} s) with co-speech gestures"
                done(ActionOutcome("succeeded", said + self._iconic_done(rid)))
                return
            why = (result.message if result is not None else "") or gh.get_goal_status_text()
            rospy.logwarn("interaction_manager: co-speech gestures of %r ended: %s", msg.text, why)
            if started:  # the speech goes on to its end without the gestures
                left = msg.duration - (rospy.get_time() - started[0])
                self._speak(request, done, msg, left, f"; gestures ended early: {why}", False)
            else:
                self._speak(request, done, msg, msg.duration, f"; without gestures: {why}")

        goal = CoSpeechGoal(text=msg.text, wav_path=msg.wav_path,
                            style=self.config.co_speech_style, timeout=msg.duration + 30.0)
        with self._lock:
            self._co_speech_goals[rid] = self._co_speech.send_goal(
                goal, transition_cb=transition, feedback_cb=feedback
            )

    # -- gaze: the conversation gaze planner on or off ---------------------------------------
    def _gaze_missing(self) -> str:
        """ "" when the planner's enable service is registered (one master look-up, no wait)."""
        name = self.config.conversation_gaze_service
        if not name:
            return "capability gaze is missing: no conversation_gaze_service configured"
        try:
            uri = rosgraph.Master(rospy.get_name()).lookupService(name)
        except Exception:  # the master answers an unknown service with an error
            uri = ""
        return "" if uri else f"capability gaze is missing: no service {name}"

    def _switch_gaze(self, enable: bool) -> str:
        """Calls the planner's enable service; "" or what went wrong."""
        name = self.config.conversation_gaze_service
        try:
            rospy.wait_for_service(name, timeout=self.config.service_timeout_s)
            reply = rospy.ServiceProxy(name, SetBool)(enable)
        except (rospy.ROSException, rospy.ServiceException) as err:
            return f"gaze: {name} failed: {err}"
        return "" if reply.success else f"gaze: {name} refused: {reply.message}"

    def _gaze(self, request: ActionRequest, done: Callable[[ActionOutcome], None]) -> None:
        try:
            enable, hold = gaze_mode(request.params), gaze_hold(request.params)
        except BehaviourError as err:
            done(ActionOutcome("invalid", str(err)))
            return
        rid = request.request_id
        if hold:
            with self._lock:
                self._gaze_holds.add(rid)  # before the call: a cancel meanwhile switches off
        error = self._switch_gaze(enable)
        with self._lock:
            cancelled = hold and rid not in self._gaze_holds
            if error:
                self._gaze_holds.discard(rid)
        if error:
            done(ActionOutcome("failed", error))
        elif cancelled and not self._gaze_holds:
            self._switch_gaze(False)  # cancelled while it was being switched on
        elif not hold:
            done(ActionOutcome("succeeded", f"conversation gaze {'on' if enable else 'off'}"))
    # -- iconic gestures ------------------------------------------------------------------------
    def _load_selector(self) -> None:
        try:
            encoder = encoder_for(self._selection.sentence_encoder)
            selector = build_selector(self._selection, encoder, log=rospy.logwarn)
        except Exception as err:  # noqa: BLE001 -- the manager runs on, say has no iconic gesture
            rospy.logerr("interaction_manager: gesture selector %s did not load: %r",
                         self._selection.selector, err)  # fmt: skip
            with self._lock:
                self._selector_state = f"failed to load: {err!r}"
            rospy.set_param("~gesture_selector", self._selector_state)
            return
        if selector is not None:
            try:  # the first selection is slow (lazy initialisation): not on a real utterance;
                # with a second of silence, so that the speech's audio path (co_speech.speech,
                # which _choose's read_wav is in, and scipy: about 40 MiB) is loaded now, not at
                # the first greeting
                import numpy as np
                from gesture_generation.co_speech.speech import SAMPLE_RATE

                selector.select("Hello.", duration_s=1.0,
                                audio=np.zeros(SAMPLE_RATE, dtype=np.float32))
            except Exception as err:  # noqa: BLE001 -- a failing one fails per say, saying why
                rospy.logwarn("interaction_manager: gesture selector warm-up: %r", err)
        with self._lock:
            self._selector, self._selector_state = selector, "ready"
        rospy.set_param("~gesture_selector", "ready")
        rospy.loginfo("interaction_manager: gesture selector %s ready", self._selection.selector)

    def _choose(self, request: ActionRequest, msg: RobotSpeech, context: list[str]) -> None:
        """Ask the selector for the utterance's iconic gesture; it is sent once the speech has
        started (``_schedule``)."""
        rid = request.request_id
        with self._lock:
            selector, state = self._selector, self._selector_state
        extra = request.params.get("context", "")
        if extra:
            context += [str(c) for c in extra] if isinstance(extra, list) else [str(extra)]
        if selector is None:
            self._no_iconic(rid, f"; no iconic gesture (selector {state})" * (state != "none"))
            return
        try:
            from gesture_generation.co_speech.speech import read_wav  # torch-free

            t0 = time.monotonic()
            audio = read_wav(msg.wav_path)
            choice = selector.select(msg.text, context, msg.duration, audio,
                                     places=list(self.places), voice=self.config.voice)  # fmt: skip
        except Exception as err:  # noqa: BLE001 -- the speech goes on without it
            rospy.logwarn("interaction_manager: gesture selection for %r failed: %s", msg.text, err)
            self._no_iconic(rid, f"; no iconic gesture ({err})")
            return
        rospy.loginfo("interaction_manager: %r: iconic gesture %s on %r at %.2f s (%s; %s; "
                      "chosen in %.2f s)", msg.text, choice.gesture, choice.word, choice.time_s,
                      choice.timing, choice.why, time.monotonic() - t0)  # fmt: skip
        if choice.gesture is None:
            self._no_iconic(rid, "; no iconic gesture")
            return
        params: dict[str, Any] = {"name": choice.gesture}
        if choice.place:
            x, y = self.places[choice.place][:2]
            robot = self.robot_pose() if self.robot_pose is not None else {}
            if robot:  # the arm on the place's side
                bearing = wrap_angle(math.atan2(y - robot["y"], x - robot["x"]) - robot["theta"])
                params["name"] = pointing_side(choice.gesture, selector.names, bearing)
            params.update(target_type="point", frame_id="map",
                          point=[x, y, self._selection.point_height_m])  # fmt: skip
        with self._lock:
            if rid not in self._iconic:  # the say was cancelled or has ended
                return
            self._iconic[rid] = (choice, _goal("gesture", goal_fields("gesture", params)))
            self._iconic_note[rid] = f"; {params['name']} on {choice.word!r}"
            self._schedule(rid)

    def _no_iconic(self, rid: str, note: str) -> None:
        with self._lock:
            if self._iconic.pop(rid, False) is None:
                self._iconic_note[rid] = note

    def _start_iconic(self, rid: str) -> None:
        """The speech starts: its gesture is sent at its word (once chosen)."""
        with self._lock:
            self._speech_started[rid] = rospy.get_time()
            self._schedule(rid)

    def _schedule(self, rid: str) -> None:
        """Send the chosen gesture at its word's time (``lead_s`` early) from the speech's
        start, once both are known (callers hold the lock)."""
        chosen, start = self._iconic.get(rid), self._speech_started.get(rid)
        if not isinstance(chosen, tuple) or start is None:
            return
        choice, goal = chosen

        def send(_event: Any) -> None:
            with self._lock:
                if rid not in self._iconic:  # the say was cancelled
                    return
                why = self.overridden("gesture")
                if why:
                    self._iconic_note[rid] = f"; no {choice.gesture}: {why}"
                    del self._iconic[rid]
                    return
                self._iconic[rid] = self._clients["gesture"].send_goal(goal)

        delay = choice.time_s - self._selection.lead_s - (rospy.get_time() - start)
        self._iconic[rid] = rospy.Timer(rospy.Duration(max(delay, 0.01)), send, oneshot=True)

    def _iconic_done(self, rid: str) -> str:
        """The say ended: forget its gesture (which plays on to its end); the note for the plan."""
        with self._lock:
            chosen = self._iconic.pop(rid, False)
            note = self._iconic_note.pop(rid, "")
            self._speech_started.pop(rid, None)
        if isinstance(chosen, rospy.Timer):  # the speech ended before the word
            chosen.shutdown()
            note += " (not sent: the speech ended before its word)"
        elif chosen is None or isinstance(chosen, tuple):
            note = "; no iconic gesture (the selector answered after the speech)"
        return note
