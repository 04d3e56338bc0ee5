"""ROS adapter of the gesture server: ``/behaviour/gesture`` and its ``/play_motion`` alias.

Both action servers feed one worker that owns the arm and head controllers. The goal lifecycle
(busy policy, preemption, the idle-motion rule, cancel, timeout, the parts claimed) is the
ROS-free :mod:`gesture_generation.lifecycle`; this adapter feeds it messages, time and joint
states. Per goal the motion is read from the parameter server (``/play_motion/motions/<name>``,
as play_motion does) and validated against the robot description; the parts it moves are
claimed on ``/robot/claims`` (role ``gesture``) and the gaze roles' handover of the head and
eyes is awaited; then it is planned from the latest ``/joint_states`` and sent as
``trajectory_msgs/JointTrajectory`` to ``/<controller>/command``, and ``/joint_states`` is
watched for progress, deviation and the goal. The claim is released when the goal ends.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping, Sequence
from dataclasses import replace
from functools import partial

import actionlib
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import JointState
from spring_common.robot_model import DEFAULT_CONTROLLERS, Frames, RobotModel, TrajectoryController
from spring_common.ros_action import start_server
from spring_common.ros_node import SubscriberWait
from spring_common.ros_ownership import PartClaims
from spring_common.ros_people import PeopleListener
from spring_common.ros_tf import TF_ERRORS, apply_transform
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from gesture_generation.config import GestureConfig
from gesture_generation.joints import JointPositions
from gesture_generation.lifecycle import (
    TARGET_PERSON,
    Code,
    End,
    GestureTask,
    Goal,
    GoalFailure,
    Outcome,
    Request,
    Scheduler,
    Stop,
    activity,
    check_controllers,
    check_request,
    claimed_parts,
    interruption,
)
from gesture_generation.motions import (
    Motion,
    MotionError,
    motions_of_document,
    parse_motion,
    parse_motions,
    validate_all,
    validate_motion,
)
from gesture_generation.planning import Plan, plan_motion
from gesture_generation.pointing import aimed_motion
from gesture_generation.targets import person_face
from spring_nvb_msgs.msg import (
    GestureAction,
    GestureFeedback,
    GestureResult,
    PlayMotionAction,
    PlayMotionResult,
)

ACTIONS = {"gesture": "/behaviour/gesture", "play_motion": "/play_motion"}  # kind: action
GAZE_PARTS = ("head", "eyes")  # the parts lower roles (look_at, gaze_manager) must hand over


def request_of(kind: str, goal) -> Request:
    """A Gesture or PlayMotion goal message as a :class:`Request`."""
    if kind != "gesture":
        return Request(goal.motion_name)
    p = goal.point
    return Request(
        goal.name,
        int(goal.target_type),
        str(goal.target_id).strip(),
        (float(p.point.x), float(p.point.y), float(p.point.z)),
        p.header.frame_id.strip().lstrip("/"),
        float(goal.timeout),
    )


class JointStates(JointPositions):
    """:class:`JointPositions` fed by ``/joint_states``, on rospy's clock."""

    def on_message(self, msg: JointState) -> None:
        if not self.update(msg.name, msg.position, rospy.get_time()):
            rospy.logwarn_throttle(
                5.0,
                "gesture: /joint_states with %d names and %d positions: ignored",
                len(msg.name),
                len(msg.position),
            )

    def latest(self, joints: Sequence[str], max_age_s: float, wait_s: float = 0.0
               ) -> dict[str, float]:
        return self.wait(joints, rospy.get_time, max_age_s, wait_s)


class GestureServer:
    """Owns the controllers' command topics, the two action servers and the gesture's claim."""

    def __init__(
        self,
        config: GestureConfig,
        model: RobotModel,
        frames: Frames,
        claims: PartClaims,
        people: PeopleListener,
        tf_buffer: tf2_ros.Buffer,
        controllers: Mapping[str, TrajectoryController] = DEFAULT_CONTROLLERS,
    ) -> None:
        self.cfg = config
        self.model = model
        self.frames = frames
        self.claims = claims
        self.people = people
        self._tf = tf_buffer
        self.groups = {c: model.joints_of_group(t.joints) for c, t in controllers.items()}
        self.parts = {c: t.part for c, t in controllers.items()}
        empty = [c for c, joints in self.groups.items() if not joints]
        if empty:
            raise ValueError(
                f"/robot/controllers: no joint of the robot description matches "
                f"the prefix of {empty}"
            )
        self._commands = {
            c: rospy.Publisher(f"/{c}/command", JointTrajectory, queue_size=1) for c in self.groups
        }
        self._look_at = rospy.Publisher(config.look_at_topic, PointStamped, queue_size=1)
        self._reach = SubscriberWait(config.controller_wait_s)
        self.joints = JointStates()
        self._joint_sub = rospy.Subscriber(
            "/joint_states", JointState, self.joints.on_message, queue_size=5
        )
        self._cv = threading.Condition()
        self.scheduler = Scheduler(config.busy_policy, config.idle_motions)
        self._servers = [
            actionlib.ActionServer(
                ACTIONS[kind], spec, partial(self._on_goal, kind), self._on_cancel,
                auto_start=False,
            )
            for kind, spec in (("gesture", GestureAction), ("play_motion", PlayMotionAction))
        ]
        self._worker = threading.Thread(target=self._run, name="gesture_worker", daemon=True)
        rospy.on_shutdown(self._wake)

    def check_library(self) -> dict[str, str]:
        """Validate every motion on the parameter server now; log and return the failures."""
        try:
            motions = parse_motions(
                motions_of_document({"motions": rospy.get_param(self.cfg.motions_param, {})})
            )
        except MotionError as err:
            rospy.logerr("gesture: %s: %s", self.cfg.motions_param, err)
            return {"*": str(err)}
        errors = validate_all(motions, self.model)
        for err in errors.values():
            rospy.logerr("gesture: %s (this motion will be refused)", err)
        rospy.loginfo(
            "gesture: %d motions under %s, %d valid",
            len(motions),
            self.cfg.motions_param,
            len(motions) - len(errors),
        )
        return errors

    def start(self) -> None:
        self._worker.start()
        for server in self._servers:
            start_server(server)

    # --- callbacks (actionlib's threads): decide, queue, never block -----------------------

    def _on_goal(self, kind: str, handle: actionlib.ServerGoalHandle) -> None:
        goal = Goal(handle.get_goal_id().id, request_of(kind, handle.get_goal()), kind, handle)
        rospy.loginfo("gesture: goal %s: '%s' on %s", goal.id, goal.name, ACTIONS[kind])
        with self._cv:
            ended = self.scheduler.submit(goal)
            self._cv.notify_all()
        for job, outcome in ended:
            if job is goal:
                handle.set_accepted()
            self._finish(job, outcome)

    def _on_cancel(self, handle: actionlib.ServerGoalHandle) -> None:
        if handle.get_goal() is None:
            return  # actionlib's record of a cancel for a goal it never had
        with self._cv:
            ended = self.scheduler.cancel(handle.get_goal_id().id)
            self._cv.notify_all()
        for job, outcome in ended:
            self._finish(job, outcome)

    def _wake(self) -> None:
        with self._cv:
            self._cv.notify_all()

    # --- the worker ----------------------------------------------------------------------

    def _run(self) -> None:
        while not rospy.is_shutdown():
            with self._cv:
                goal = self.scheduler.start_next()
                if goal is None:
                    self._cv.wait(0.5)
            if goal is None:
                self.claims.release()  # idle: no-op unless the last goal handed over to none
                continue
            try:
                outcome = self._play(goal)
            except Exception as err:  # noqa: BLE001 - the server must survive any goal
                rospy.logerr("gesture: goal '%s' failed unexpectedly: %r", goal.name, err)
                self._hold_all()
                outcome = Outcome(End.ABORTED, Code.OTHER_ERROR, f"internal error: {err!r}")
            finally:
                with self._cv:
                    self.scheduler.finished(goal)
                    handing_over = self.scheduler.pending is not None
                if not handing_over:  # the next goal's claim replaces this one at once
                    self.claims.release()
            self._finish(goal, outcome)

    def _play(self, goal: Goal) -> Outcome:
        started = rospy.get_time()
        goal.token.set_accepted()
        try:
            check_request(goal.request)
            motion, look = self._prepare(goal.request)
        except GoalFailure as failure:
            rospy.logwarn("gesture: '%s' refused: %s", goal.name, failure.message)
            return Outcome(End.ABORTED, failure.code, failure.message, rospy.get_time() - started)
        self._claim(goal, motion)
        unheard = self._unheard_controllers(motion)
        if unheard:
            rospy.logwarn("gesture: '%s' refused: %s", goal.name, unheard)
            return Outcome(End.ABORTED, Code.OTHER_ERROR, unheard, rospy.get_time() - started)
        ended = interruption(goal, rospy.get_time() - started)
        if ended is not None:  # preempted or cancelled during the handover: nothing was sent
            return replace(ended, stop=Stop.NONE)
        try:
            current = self.joints.latest(
                motion.joints, self.cfg.joint_state_timeout_s, self.cfg.joint_state_wait_s
            )
        except GoalFailure as failure:
            return Outcome(End.ABORTED, failure.code, failure.message, rospy.get_time() - started)
        plan = plan_motion(
            motion, current, self.model, self.cfg.approach_speed_radps, self.cfg.approach_min_s
        )
        self._send(plan)
        if look is not None:
            self._look_at.publish(look)
        task = GestureTask(
            goal, plan, self.cfg.tolerances, started, rospy.get_time(), plan.split(self.groups)
        )
        while not rospy.is_shutdown():
            actual, problem = None, ""
            try:
                actual = self.joints.latest(plan.joints, self.cfg.joint_state_timeout_s)
            except GoalFailure as failure:
                problem = failure.message
            tick = task.tick(
                rospy.get_time(),
                None if actual is None else np.array([actual[j] for j in plan.joints]),
                problem,
            )
            if tick.resend:
                plan = self._send_again(goal, motion, actual, tick.resend, task)
                continue
            if tick.progress is not None and goal.kind == "gesture":
                goal.token.publish_feedback(GestureFeedback(progress=tick.progress))
            if tick.outcome is not None:
                return self._stop(tick.outcome, plan.joints)
            with self._cv:
                if interruption(goal, 0.0) is None:
                    self._cv.wait(1.0 / self.cfg.rate_hz)
        self._hold(plan.joints)
        return Outcome(End.ABORTED, Code.OTHER_ERROR, "node shutting down")

    def _send_again(
        self,
        goal: Goal,
        motion: Motion,
        current: Mapping[str, float],
        silent: Sequence[str],
        task: GestureTask,
    ) -> Plan:
        """The motion planned again from ``current`` and sent, for controllers that did not
        take their trajectory (``Tick.resend``); ``task`` tracks the new plan."""
        elapsed = rospy.get_time() - task.sent_s
        heard = ", ".join(
            f"{self._commands[c].resolved_name}: {self._commands[c].get_num_connections()}"
            for c in silent
        )
        rospy.logwarn(
            "gesture: '%s': the joints of %s had not started to move %.2f s after the "
            "trajectory was sent (subscribers connected: %s); sending the motion again from "
            "where the joints are",
            goal.name,
            ", ".join(silent),
            elapsed,
            heard,
        )
        plan = plan_motion(
            motion, current, self.model, self.cfg.approach_speed_radps, self.cfg.approach_min_s
        )
        self._send(plan)
        task.restart(plan, rospy.get_time())
        return plan

    def _unheard_controllers(self, motion: Motion) -> str:
        """Waits until the motion's command topics reach their subscribers; '' when each one
        has a subscriber, else what is missing (a trajectory published to none is lost)."""
        used = [c for c, joints in self.groups.items() if set(joints) & set(motion.joints)]
        self._reach.wait([self._commands[c] for c in used])
        silent = [c for c in used if self._commands[c].get_num_connections() == 0]
        if not silent:
            return ""
        topics = ", ".join(self._commands[c].resolved_name for c in silent)
        return f"nothing subscribes to {topics}: is the controller running? (nothing was sent)"

    def _claim(self, goal: Goal, motion: Motion) -> None:
        """Claim the parts ``motion`` moves; wait for the gaze roles to yield the head and eyes."""
        parts = claimed_parts(
            motion.joints, self.groups, self.parts, goal.request.has_target
        )
        self.claims.claim(parts, activity(goal.request))
        gaze = [p for p in parts if p in GAZE_PARTS]
        if gaze:
            left = self.claims.wait_for_handover(gaze)
            if left:
                rospy.logwarn(
                    "gesture: '%s': %s did not yield %s within %.1f s; playing anyway",
                    goal.name,
                    ", ".join(left),
                    ", ".join(gaze),
                    self.claims.config.handover_timeout_s,
                )

    def _stop(self, outcome: Outcome, joints: Sequence[str]) -> Outcome:
        if outcome.stop is Stop.HOLD:
            self._hold(joints)
        elif outcome.stop is Stop.REST:
            return replace(outcome, message=f"{outcome.message}; {self._go_to_rest()}")
        return outcome

    def _prepare(self, request: Request) -> tuple[Motion, PointStamped | None]:
        """The motion to play (aimed at the target, if any) and the eyes' target message."""
        motion = self._motion(request.name)
        if not request.has_target:
            check_controllers(motion.joints, self.groups, motion.name)
            return motion, None
        target = self._target(request)
        look = PointStamped()
        look.header.stamp = rospy.Time.now()
        look.header.frame_id = self.frames.base
        look.point.x, look.point.y, look.point.z = target.tolist()
        if request.name in self.cfg.pointing:
            try:
                motion = self._aimed(motion, request.name, target)
            except MotionError as err:
                raise GoalFailure(Code.TRAJECTORY_ERROR, f"pointing at the target: {err}") from None
        check_controllers(motion.joints, self.groups, motion.name)
        return motion, look

    def _motion(self, name: str) -> Motion:
        key = f"{self.cfg.motions_param}/{name}"
        if not rospy.has_param(key):
            known = sorted(rospy.get_param(self.cfg.motions_param, {}) or {})
            raise GoalFailure(
                Code.MOTION_NOT_FOUND,
                f"unknown motion '{name}' (no parameter {key}); known: "
                f"{', '.join(known) or 'none'}",
            )
        try:
            motion = parse_motion(name, rospy.get_param(key))
            validate_motion(motion, self.model)
        except MotionError as err:
            raise GoalFailure(Code.TRAJECTORY_ERROR, str(err)) from None
        return motion

    def _target(self, request: Request) -> np.ndarray:
        """The target in the base frame (m); a person is aimed at their face."""
        if request.target_type == TARGET_PERSON:
            ref = self.people.reference_frame
            face = self._person_face(request.target_id)
            return self._in_base(ref, np.array(face), f"person '{request.target_id}'")
        # TARGET_POINT: check_request refused the other types
        return self._in_base(
            request.frame_id, np.array(request.point), f"point in '{request.frame_id}'"
        )

    def _person_face(self, person_id: str) -> tuple[float, float, float]:
        """The face of a fresh person; waits up to ``tf_timeout_s`` for one just appearing."""
        deadline = rospy.get_time() + self.cfg.tf_timeout_s
        while True:
            try:
                return person_face(
                    person_id,
                    self.people.persons(),
                    self.people.tracked_ids(),
                    self.cfg.face_heights,
                )
            except GoalFailure:
                if rospy.get_time() >= deadline or rospy.is_shutdown():
                    raise
            rospy.sleep(0.05)

    def _in_base(self, frame: str, xyz: np.ndarray, what: str) -> np.ndarray:
        try:
            tf = self._tf.lookup_transform(
                self.frames.base, frame, rospy.Time(0), rospy.Duration(self.cfg.tf_timeout_s)
            )
        except TF_ERRORS as err:
            raise GoalFailure(
                Code.INVALID_GOAL,
                f"unknown target {what}: no transform from "
                f"'{frame}' to '{self.frames.base}' ({err})",
            ) from None
        return apply_transform(tf, xyz)

    def _aimed(self, motion: Motion, name: str, target: np.ndarray) -> Motion:
        """The pointing motion with its held pose aimed at ``target`` (arm, head)."""
        cfg = self.cfg
        aimed, head, arm = aimed_motion(
            motion,
            self.model,
            self.frames.base,
            self.frames.eyes,
            cfg.pointing[name],
            target,
            cfg.point_hold_s,
            cfg.point_speed_radps,
        )
        rospy.loginfo(
            "gesture: %s aims at %s: head off by %.2f rad, arm by %.2f rad",
            name,
            np.round(target, 2).tolist(),
            head.error_rad,
            arm.error_rad,
        )
        validate_motion(aimed, self.model)
        return aimed

    # --- commands ------------------------------------------------------------------------

    def _send(self, plan: Plan) -> None:
        for controller, columns in plan.split(self.groups).items():
            msg = JointTrajectory()
            msg.header.stamp = rospy.Time.now()
            msg.joint_names = [plan.joints[c] for c in columns]
            for k in range(1, len(plan.times)):
                msg.points.append(
                    JointTrajectoryPoint(
                        positions=plan.positions[k, columns].tolist(),
                        velocities=plan.velocities[k, columns].tolist(),
                        time_from_start=rospy.Duration(float(plan.times[k])),
                    )
                )
            self._commands[controller].publish(msg)

    def _hold(self, joints: Sequence[str]) -> None:
        """Stop ``joints`` where they are now (a one-point trajectory at the measured state)."""
        try:
            now = self.joints.latest(joints, float("inf"))
        except GoalFailure:
            return
        motion = Motion(
            "hold", tuple(joints), np.array([0.1]), np.array([[now[j] for j in joints]])
        )
        self._send(plan_motion(motion, now, self.model, approach_min_s=0.1))

    def _hold_all(self) -> None:
        self._hold([j for joints in self.groups.values() for j in joints])

    def _go_to_rest(self) -> str:
        try:
            rest = self._motion(self.cfg.rest_motion)
            current = self.joints.latest(
                rest.joints, self.cfg.joint_state_timeout_s, self.cfg.joint_state_wait_s
            )
        except GoalFailure as failure:
            self._hold_all()
            return f"no rest pose ({failure.message}); the joints stopped where they were"
        self._send(
            plan_motion(
                rest, current, self.model, self.cfg.approach_speed_radps, self.cfg.approach_min_s
            )
        )
        return f"the arms return to the rest pose '{self.cfg.rest_motion}'"

    def _finish(self, goal: Goal, outcome: Outcome) -> None:
        if goal.kind == "gesture":
            result = GestureResult(
                error_code=int(outcome.code), message=outcome.message, duration=outcome.duration_s
            )
        else:  # play_motion has no INVALID_GOAL
            code = Code.OTHER_ERROR if outcome.code is Code.INVALID_GOAL else outcome.code
            result = PlayMotionResult(error_code=int(code), error_string=outcome.message)
        rospy.loginfo("gesture: goal %s: '%s' %s after %.1f s: %s", goal.id, goal.name,
                      outcome.end.value, outcome.duration_s, outcome.message)
        handle = goal.token
        if outcome.end is End.SUCCEEDED:
            handle.set_succeeded(result, outcome.message)
        elif outcome.end is End.CANCELLED:
            handle.set_canceled(result, outcome.message)
        else:
            handle.set_aborted(result, outcome.message)
