"""ROS adapter of the gesture server: ``/behaviour/gesture`` and its ``/play_motion`` alias.

Both action servers feed one worker that owns the arm and head controllers, so a goal on either
preempts (or, with ``busy_policy: reject``, is refused with CONTROLLER_BUSY by) a goal playing on
the other. Per goal the motion is read from the parameter server (``/play_motion/motions/<name>``,
as play_motion does), validated against the robot description, planned from the latest
``/joint_states`` and sent as ``trajectory_msgs/JointTrajectory`` to ``/<controller>/command``;
``/joint_states`` is then watched for progress, deviation and the goal.
"""

from __future__ import annotations

import re
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial

import actionlib
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import JointState
from spring_common.robot_model import Frames, RobotModel
from spring_common.ros_tf import TF_ERRORS, apply_transform
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from gesture_generation.config import GestureConfig
from gesture_generation.motions import (
    Motion,
    MotionError,
    motions_of_document,
    parse_motion,
    parse_motions,
    validate_all,
    validate_motion,
)
from gesture_generation.planning import Plan, State, Tracker, plan_motion
from gesture_generation.pointing import aim_chain, pointing_motion
from spring_nvb_msgs.msg import (
    GestureAction,
    GestureFeedback,
    GestureGoal,
    GestureResult,
    PlayMotionAction,
    PlayMotionResult,
)

SUCCEEDED = GestureResult.SUCCEEDED
MOTION_NOT_FOUND = GestureResult.MOTION_NOT_FOUND
CONTROLLER_BUSY = GestureResult.CONTROLLER_BUSY
TRAJECTORY_ERROR = GestureResult.TRAJECTORY_ERROR
GOAL_NOT_REACHED = GestureResult.GOAL_NOT_REACHED
OTHER_ERROR = GestureResult.OTHER_ERROR
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
_PERSON_ID = re.compile(r"[A-Za-z0-9_]+")


class GoalFailure(Exception):
    """A goal that cannot be played: its result code and a readable reason."""

    def __init__(self, code: int, message: str) -> None:
        super().__init__(message)
        self.code = code
        self.message = message


@dataclass
class Request:
    """A goal of either action, in one form."""

    name: str
    target_type: int = GestureGoal.TARGET_NONE
    target_id: str = ""
    point: PointStamped | None = None
    timeout_s: float = 0.0


class Job:
    """A goal handle with its request and what the callbacks asked of it (under the lock)."""

    def __init__(self, handle: actionlib.ServerGoalHandle, kind: str, request: Request) -> None:
        self.handle = handle
        self.kind = kind
        self.request = request
        self.cancel = False
        self.preempted_by: str | None = None
        self.id = handle.get_goal_id().id


class JointStates:
    """Latest position of every joint seen on ``/joint_states``, with its receive time."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._positions: dict[str, float] = {}
        self._stamps: dict[str, float] = {}

    def update(self, msg: JointState) -> None:
        if len(msg.position) != len(msg.name):
            rospy.logwarn_throttle(
                5.0,
                "gesture: /joint_states with %d names and %d positions: ignored",
                len(msg.name),
                len(msg.position),
            )
            return
        now = rospy.get_time()
        with self._lock:
            for name, position in zip(msg.name, msg.position, strict=True):
                if np.isfinite(position):
                    self._positions[name] = float(position)
                    self._stamps[name] = now

    def get(self, joints: Sequence[str], max_age_s: float) -> dict[str, float]:
        """Positions of ``joints``; raises GoalFailure when one is missing or stale."""
        now = rospy.get_time()
        with self._lock:
            missing = [j for j in joints if j not in self._positions]
            stale = [j for j in joints if j in self._stamps and now - self._stamps[j] > max_age_s]
            if missing or stale:
                what = (
                    f"no position of {', '.join(missing)}"
                    if missing
                    else f"{', '.join(stale)} not updated for more than {max_age_s} s"
                )
                raise GoalFailure(OTHER_ERROR, f"/joint_states: {what}; is the robot running?")
            return {j: self._positions[j] for j in joints}


class GestureServer:
    """Owns the controllers' command topics and the two action servers."""

    def __init__(self, config: GestureConfig, model: RobotModel, frames: Frames) -> None:
        self.cfg = config
        self.model = model
        self.frames = frames
        self.groups = {c: model.joints_of_group(prefix) for c, prefix in config.controllers.items()}
        empty = [c for c, joints in self.groups.items() if not joints]
        if empty:
            raise ValueError(
                f"parameter controllers: no joint of the robot description matches "
                f"the prefix of {empty}"
            )
        self._commands = {
            c: rospy.Publisher(f"/{c}/command", JointTrajectory, queue_size=1) for c in self.groups
        }
        self._look_at = rospy.Publisher(config.look_at_topic, PointStamped, queue_size=1)
        self._tf = tf2_ros.Buffer()
        self._tf_listener = tf2_ros.TransformListener(self._tf)
        self.joints = JointStates()
        self._joint_sub = rospy.Subscriber(
            "/joint_states", JointState, self.joints.update, queue_size=5
        )
        self._cv = threading.Condition()
        self._active: Job | None = None
        self._pending: Job | None = None
        self._servers = [
            actionlib.ActionServer(
                "/behaviour/gesture",
                GestureAction,
                partial(self._on_goal, "gesture"),
                self._on_cancel,
                auto_start=False,
            ),
            actionlib.ActionServer(
                "/play_motion",
                PlayMotionAction,
                partial(self._on_goal, "play_motion"),
                self._on_cancel,
                auto_start=False,
            ),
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
            server.start()

    # --- callbacks (actionlib's threads): decide, queue, never block -----------------------

    def _on_goal(self, kind: str, handle: actionlib.ServerGoalHandle) -> None:
        goal = handle.get_goal()
        if kind == "gesture":
            request = Request(
                goal.name, goal.target_type, goal.target_id, goal.point, float(goal.timeout)
            )
        else:
            request = Request(goal.motion_name)
        job = Job(handle, kind, request)
        with self._cv:
            busy = self._active or self._pending
            if busy and self.cfg.busy_policy == "reject":
                handle.set_accepted()
                self._finish(
                    job,
                    "aborted",
                    CONTROLLER_BUSY,
                    f"busy playing '{busy.request.name}' (busy_policy: reject)",
                    0.0,
                )
                return
            if self._pending is not None:
                self._finish(
                    self._pending,
                    "cancelled",
                    OTHER_ERROR,
                    f"superseded by '{request.name}' before it started",
                    0.0,
                )
            if self._active is not None:
                self._active.preempted_by = request.name
            self._pending = job
            self._cv.notify_all()

    def _on_cancel(self, handle: actionlib.ServerGoalHandle) -> None:
        goal_id = handle.get_goal_id().id
        with self._cv:
            if self._pending is not None and self._pending.id == goal_id:
                self._finish(
                    self._pending, "cancelled", OTHER_ERROR, "cancelled before it started", 0.0
                )
                self._pending = None
            elif self._active is not None and self._active.id == goal_id:
                self._active.cancel = True
            self._cv.notify_all()

    def _wake(self) -> None:
        with self._cv:
            self._cv.notify_all()

    # --- the worker ----------------------------------------------------------------------

    def _run(self) -> None:
        while not rospy.is_shutdown():
            with self._cv:
                while self._pending is None and not rospy.is_shutdown():
                    self._cv.wait(0.5)
                job, self._pending = self._pending, None
                self._active = job
            if job is None:
                return
            try:
                self._execute(job)
            except Exception as err:  # noqa: BLE001 - the server must survive any goal
                rospy.logerr("gesture: goal '%s' failed unexpectedly: %r", job.request.name, err)
                self._hold_all()
                self._finish(job, "aborted", OTHER_ERROR, f"internal error: {err!r}", 0.0)
            finally:
                with self._cv:
                    self._active = None

    def _execute(self, job: Job) -> None:
        started = rospy.get_time()
        job.handle.set_accepted()
        try:
            plan, look = self._prepare(job.request)
        except GoalFailure as failure:
            rospy.logwarn("gesture: '%s' refused: %s", job.request.name, failure.message)
            self._finish(job, "aborted", failure.code, failure.message, rospy.get_time() - started)
            return
        self._send(plan)
        if look is not None:
            self._look_at.publish(look)
        sent = rospy.get_time()
        tracker = Tracker(plan, self.cfg.tolerances)
        timeout_s = job.request.timeout_s
        while not rospy.is_shutdown():
            elapsed = rospy.get_time() - sent
            with self._cv:
                cancel, preempted_by = job.cancel, job.preempted_by
            if preempted_by is not None:  # the next goal plans from wherever the joints are
                self._finish(
                    job,
                    "cancelled",
                    OTHER_ERROR,
                    f"preempted by '{preempted_by}' after {elapsed:.2f} s",
                    elapsed,
                )
                return
            if cancel:
                message = self._go_to_rest()
                self._finish(job, "cancelled", OTHER_ERROR, f"cancelled; {message}", elapsed)
                return
            if timeout_s > 0 and elapsed > timeout_s:
                self._hold(plan.joints)
                self._finish(
                    job,
                    "aborted",
                    GOAL_NOT_REACHED,
                    f"timed out after {timeout_s:.2f} s of {plan.duration_s:.2f} s; the "
                    "joints stopped where they were",
                    elapsed,
                )
                return
            try:
                actual = self.joints.get(plan.joints, self.cfg.joint_state_timeout_s)
            except GoalFailure as failure:
                self._hold(plan.joints)
                self._finish(job, "aborted", failure.code, failure.message, elapsed)
                return
            status = tracker.update(elapsed, np.array([actual[j] for j in plan.joints]))
            if job.kind == "gesture":
                job.handle.publish_feedback(GestureFeedback(progress=status.progress))
            if status.state is State.SUCCEEDED:
                self._finish(
                    job,
                    "succeeded",
                    SUCCEEDED,
                    f"'{plan.name}' played in {elapsed:.2f} s",
                    rospy.get_time() - started,
                )
                return
            if status.state in (State.PATH_ERROR, State.GOAL_NOT_REACHED):
                self._hold(plan.joints)
                self._finish(job, "aborted", GOAL_NOT_REACHED, status.message, elapsed)
                return
            with self._cv:
                if not (job.cancel or job.preempted_by):
                    self._cv.wait(1.0 / self.cfg.rate_hz)

    def _prepare(self, request: Request) -> tuple[Plan, PointStamped | None]:
        motion = self._motion(request.name)
        look = None
        if request.target_type != GestureGoal.TARGET_NONE:
            target = self._target(request)
            look = PointStamped()
            look.header.stamp = rospy.Time.now()
            look.header.frame_id = self.frames.base
            look.point.x, look.point.y, look.point.z = target.tolist()
            if request.name in self.cfg.pointing:
                try:
                    motion = self._aimed(motion, request.name, target)
                except MotionError as err:
                    raise GoalFailure(TRAJECTORY_ERROR, f"pointing at the target: {err}") from None
        current = self.joints.get(motion.joints, self.cfg.joint_state_timeout_s)
        plan = plan_motion(
            motion, current, self.model, self.cfg.approach_speed_radps, self.cfg.approach_min_s
        )
        try:
            plan.split(self.groups)
        except MotionError as err:
            raise GoalFailure(TRAJECTORY_ERROR, str(err)) from None
        return plan, look

    def _motion(self, name: str) -> Motion:
        if not _NAME.fullmatch(name or ""):
            raise GoalFailure(
                MOTION_NOT_FOUND, f"'{name}' is not a motion name (letters, digits, _)"
            )
        key = f"{self.cfg.motions_param}/{name}"
        if not rospy.has_param(key):
            known = sorted(rospy.get_param(self.cfg.motions_param, {}) or {})
            raise GoalFailure(
                MOTION_NOT_FOUND,
                f"unknown motion '{name}' (no parameter {key}); known: "
                f"{', '.join(known) or 'none'}",
            )
        try:
            motion = parse_motion(name, rospy.get_param(key))
            validate_motion(motion, self.model)
        except MotionError as err:
            raise GoalFailure(TRAJECTORY_ERROR, str(err)) from None
        return motion

    def _target(self, request: Request) -> np.ndarray:
        """The target in the base frame (m); a person is aimed at ``person_target_height_m``."""
        if request.target_type == GestureGoal.TARGET_PERSON:
            if not _PERSON_ID.fullmatch(request.target_id or ""):
                raise GoalFailure(OTHER_ERROR, f"invalid person id '{request.target_id}'")
            frame = self.cfg.person_frame_prefix + request.target_id
            point = self._in_base(frame, np.zeros(3), f"person '{request.target_id}'")
            point[2] = self.cfg.person_target_height_m
            return point
        if request.target_type == GestureGoal.TARGET_POINT:
            p = request.point
            xyz = np.array([p.point.x, p.point.y, p.point.z], dtype=float)
            if not np.all(np.isfinite(xyz)):
                raise GoalFailure(OTHER_ERROR, f"target point {xyz.tolist()} is not finite")
            if not p.header.frame_id:
                raise GoalFailure(OTHER_ERROR, "target point has no header.frame_id")
            return self._in_base(p.header.frame_id, xyz, f"point in '{p.header.frame_id}'")
        raise GoalFailure(
            OTHER_ERROR,
            f"target_type {request.target_type} is not one of "
            "TARGET_NONE=0, TARGET_PERSON=1, TARGET_POINT=2",
        )

    def _in_base(self, frame: str, xyz: np.ndarray, what: str) -> np.ndarray:
        try:
            tf = self._tf.lookup_transform(
                self.frames.base,
                frame.lstrip("/"),
                rospy.Time(0),
                rospy.Duration(self.cfg.tf_timeout_s),
            )
        except TF_ERRORS as err:
            raise GoalFailure(
                OTHER_ERROR,
                f"unknown target {what}: no transform from "
                f"'{frame}' to '{self.frames.base}' ({err})",
            ) from None
        return apply_transform(tf, xyz)

    def _aimed(self, motion: Motion, name: str, target: np.ndarray) -> Motion:
        """The pointing motion with its held pose aimed at ``target`` (arm, head)."""
        held = dict(
            zip(
                motion.joints, motion.positions[max(len(motion.times) - 2, 0)].tolist(), strict=True
            )
        )
        head = aim_chain(
            self.model, self.frames.base, self.frames.eyes, target, "x_axis", seed=held
        )
        arm = aim_chain(
            self.model,
            self.frames.base,
            self.cfg.pointing[name],
            target,
            "from_root_joint",
            seed=held,
        )
        rospy.loginfo(
            "gesture: %s aims at %s: head off by %.2f rad, arm by %.2f rad",
            name,
            np.round(target, 2).tolist(),
            head.error_rad,
            arm.error_rad,
        )
        aimed = pointing_motion(
            motion,
            {**arm.positions, **head.positions},
            self.model,
            self.cfg.point_hold_s,
            self.cfg.point_speed_radps,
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
            now = self.joints.get(joints, float("inf"))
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
            current = self.joints.get(rest.joints, self.cfg.joint_state_timeout_s)
        except GoalFailure as failure:
            self._hold_all()
            return f"no rest pose ({failure.message}); the joints stopped where they were"
        self._send(
            plan_motion(
                rest, current, self.model, self.cfg.approach_speed_radps, self.cfg.approach_min_s
            )
        )
        return f"the arms return to the rest pose '{self.cfg.rest_motion}'"

    def _finish(self, job: Job, outcome: str, code: int, message: str, duration_s: float) -> None:
        if job.kind == "gesture":
            result = GestureResult(error_code=code, message=message, duration=duration_s)
        else:
            result = PlayMotionResult(error_code=code, error_string=message)
        if outcome == "succeeded":
            job.handle.set_succeeded(result, message)
        elif outcome == "cancelled":
            job.handle.set_canceled(result, message)
        else:
            job.handle.set_aborted(result, message)
