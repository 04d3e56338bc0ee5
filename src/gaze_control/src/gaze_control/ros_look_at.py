"""The /behaviour/look_at action server (spring_nvb_msgs/LookAt): the ROS side of task.py.

Each goal is validated, its target resolved (TF for points, PeopleListener for persons and
groups), then :class:`gaze_control.task.LookAtTask` is ticked at ``rate_hz`` with the target in the
robot's base frame and the head's angles from /joint_states; a target out of view is looked for
where it was last seen (the robot may be turning) until ``lost_timeout_s``. A person goal for
someone not tracked now but seen within ``person_memory_s`` starts that way (a timer notes where
each tracked person is, 10 Hz) instead of being INVALID_GOAL; so does a group goal for a group
published within ``group_memory_s`` (where it was looked at then: right after joining a group,
the camera may hold only one of its members, and the group is published once two are seen).

Part ownership (role ``look_at`` in /robot/ownership: below ``gesture``, above
``gaze_manager``): while a goal runs the server claims ``head`` and ``eyes`` on /robot/claims
(activity ``LookAt <target>``; the gaze manager yields them), and releases them when it ends.
While a gesture holds the head the server sends nothing to the head or the eyes, moves the head
to ``yielded`` in its claim at once (claims' ``on_change``), and the goal keeps running: its
feedback says ``held`` and ``held_by``, the task's lost timer and settling stand still, its
timeout counts; afterwards it takes the head back and picks up its target.
Every goal ends with a hold command (the head stops where it is; not while a gesture holds it),
the eyes pinned where they look now in the base frame (the gaze manager then follows the robot,
not the old target), and a result whose ``status`` says why; SUCCEEDED goals are
actionlib-succeeded, PREEMPTED ones preempted, the rest aborted.
"""

from __future__ import annotations

import math
import threading

import actionlib
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PointStamped
from spring_common.robot_model import Frames
from spring_common.ros_action import end_goal, start_server
from spring_common.ros_people import PeopleListener
from spring_common.ros_tf import TF_ERRORS, apply_transform

from gaze_control.config import LookAtServerConfig
from gaze_control.control import HeadController
from gaze_control.geometry import HeadKinematics
from gaze_control.ros_common import EYES_TOPIC, GAZE_PARTS, GazeClaim, HeadCommander, HeadState
from gaze_control.targets import PersonMemory, group_target, person_face
from gaze_control.task import GoalSpec, LookAtTask, Outcome, Status, TargetType, validate_goal
from spring_nvb_msgs.msg import LookAtAction, LookAtFeedback, LookAtGoal, LookAtResult

ACTION = "/behaviour/look_at"
ROLE = "look_at"
MEMORY_PERIOD_S = 0.1  # how often where the tracked people are is noted (s)

SeenAt = tuple[tuple[float, float, float], str]  # a point, its frame


class TargetUnavailable(Exception):
    """This tick the target has no position (frame missing, person stale, group empty)."""


def goal_spec(goal: LookAtGoal, default_frame: str) -> GoalSpec:
    """The message as a plain GoalSpec; an empty point frame means the robot's base frame."""
    p = goal.point.point
    return GoalSpec(
        target_type=int(goal.target_type), target_id=str(goal.target_id).strip(),
        point=(float(p.x), float(p.y), float(p.z)),
        frame_id=goal.point.header.frame_id.strip() or default_frame,
        timeout_s=float(goal.timeout), track=bool(goal.track))


class LookAtServer:
    """Owns the action server, the head command publisher and the eyes' target publisher."""

    def __init__(self, config: LookAtServerConfig, kin: HeadKinematics, frames: Frames,
                 tf_buffer: tf2_ros.Buffer, people: PeopleListener) -> None:
        self.config = config
        self.kin = kin
        self.frames = frames
        self.tf = tf_buffer
        self.people = people
        self.controller = HeadController(kin, config.controller)
        self.head = HeadState(kin)
        self.commander = HeadCommander(kin)
        self.eyes = rospy.Publisher(EYES_TOPIC, PointStamped, queue_size=1)
        self.claim = GazeClaim(ROLE)  # released: claims head and eyes while a goal runs
        self.memory = PersonMemory(config.person_memory_s)
        self.group_memory = PersonMemory(config.group_memory_s, "group_memory_s")
        self._memory_lock = threading.Lock()
        self._memory_timer = rospy.Timer(rospy.Duration(MEMORY_PERIOD_S), self._note_people)
        self.server = actionlib.SimpleActionServer(ACTION, LookAtAction, self._execute,
                                                   auto_start=False)
        start_server(self.server)
        rospy.loginfo("look_at: %s ready (head joints %s, %s; eyes %s)", ACTION,
                      kin.pan.name, kin.tilt.name, kin.gaze_link)

    # target resolution ----------------------------------------------------------------------
    def _to_base(self, frame: str, point: tuple[float, float, float]) -> np.ndarray:
        try:
            tf = self.tf.lookup_transform(self.frames.base, frame, rospy.Time(0))
        except TF_ERRORS as err:
            raise TargetUnavailable(f"no transform {frame} -> {self.frames.base}: {err}") from None
        return apply_transform(tf, np.asarray(point, dtype=float))

    def _robot_xy(self, frame: str) -> tuple[float, float]:
        xyz = self._to_frame(frame)
        return float(xyz[0]), float(xyz[1])

    def _to_frame(self, frame: str) -> np.ndarray:
        try:
            tf = self.tf.lookup_transform(frame, self.frames.base, rospy.Time(0))
        except TF_ERRORS as err:
            raise TargetUnavailable(f"no transform {self.frames.base} -> {frame}: {err}") from None
        return apply_transform(tf, np.zeros(3))

    def _resolve(self, goal: GoalSpec) -> tuple[np.ndarray, tuple[float, float, float], str]:
        """(point in base, point in its own frame, its frame) of the target now."""
        if goal.target_type == TargetType.POINT:
            return self._to_base(goal.frame_id, goal.point), goal.point, goal.frame_id
        ref = self.people.reference_frame
        if goal.target_type == TargetType.PERSON:
            person = self.people.person(goal.target_id)
            if person is None:
                raise TargetUnavailable(f"person '{goal.target_id}' is not tracked (or stale)")
            face = person_face(person, self.config.face_height)
            return self._to_base(ref, face), face, ref
        members = self.people.groups().get(goal.target_id)
        if not members:
            raise TargetUnavailable(f"group '{goal.target_id}' is not published (or stale)")
        found = group_target(self.config.group_policy, members, self.people.persons(),
                             self._robot_xy(ref), self.config.face_height)
        if found is None:
            raise TargetUnavailable(f"no member of group '{goal.target_id}' is tracked")
        return self._to_base(ref, found[0]), found[0], ref

    def _note_people(self, _event: object) -> None:
        now = rospy.get_time()
        persons = self.people.persons()
        faces = {pid: person_face(person, self.config.face_height)
                 for pid, person in persons.items()}
        groups, published = {}, self.people.groups()
        try:
            robot_xy = self._robot_xy(self.people.reference_frame) if published else (0.0, 0.0)
        except TargetUnavailable:
            published = {}  # no robot pose now: the groups are noted at a later tick
        for gid, members in published.items():
            found = group_target(self.config.group_policy, members, persons, robot_xy,
                                 self.config.face_height)
            if found is not None:
                groups[gid] = found[0]
        with self._memory_lock:
            for pid, face in faces.items():
                self.memory.see(pid, face, now)
            for gid, point in groups.items():
                self.group_memory.see(gid, point, now)

    def _memory_of(self, target_type: TargetType) -> PersonMemory | None:
        """Where persons (groups) were last seen, for a person (group) goal; None otherwise."""
        return {TargetType.PERSON: self.memory, TargetType.GROUP: self.group_memory}.get(
            target_type)

    def _recall(self, goal: GoalSpec) -> SeenAt | None:
        """Where a person goal's person (a group goal's group) was last seen, if recently
        (person_memory_s, group_memory_s)."""
        memory = self._memory_of(goal.target_type)
        if memory is None:
            return None
        with self._memory_lock:
            point = memory.recall(goal.target_id, rospy.get_time())
        return None if point is None else (point, self.people.reference_frame)

    def _check_target(self, goal: GoalSpec) -> tuple[str | None, SeenAt | None]:
        """(None, None) if the target can be found within frame_wait_s; (None, where) for a
        person not tracked now but seen recently; else (why it is an invalid goal, None)."""
        deadline = rospy.get_time() + self.config.frame_wait_s
        while True:
            try:
                self._resolve(goal)
                return None, None
            except TargetUnavailable as err:
                last = str(err)
            recalled = self._recall(goal)
            if recalled is not None:
                memory_s = self._memory_of(goal.target_type).memory_s
                rospy.loginfo(f"look_at: {goal.describe()} is not tracked now but was seen "
                              f"within {memory_s:.1f} s: looking where")
                return None, recalled
            if rospy.get_time() >= deadline or rospy.is_shutdown():
                break
            rospy.sleep(0.05)
        if goal.target_type == TargetType.PERSON:
            known = sorted(self.people.persons())
            with self._memory_lock:
                recent = self.memory.recent(rospy.get_time())
            return (f"unknown person id '{goal.target_id}': not tracked; tracked persons: "
                    f"{known}; seen within {self.config.person_memory_s:.1f} s: {recent}"), None
        if goal.target_type == TargetType.GROUP:
            known = sorted(self.people.groups())
            with self._memory_lock:
                recent = self.group_memory.recent(rospy.get_time())
            return (f"unknown group id '{goal.target_id}' ({last}); published groups: "
                    f"{known}; seen within {self.config.group_memory_s:.1f} s: {recent}"), None
        return f"target frame '{goal.frame_id}' cannot be used: {last}", None

    # goal execution -------------------------------------------------------------------------
    def _execute(self, msg: LookAtGoal) -> None:
        start = rospy.get_time()
        try:
            outcome = self._run(msg, start)
        except Exception as err:  # never let one goal take the server down
            rospy.logerr("look_at: goal failed with %r", err)
            outcome = Outcome(Status.FAILED, f"internal error: {err!r}", 0.0, 0.0,
                              rospy.get_time() - start)
        finally:
            self.claim.stop()
        result = LookAtResult(status=int(outcome.status), message=outcome.message,
                              pan_error=outcome.pan_error, tilt_error=outcome.tilt_error,
                              duration=outcome.duration_s)
        end_goal(self.server, "look_at", outcome.status.name, result, outcome.message)

    def _run(self, msg: LookAtGoal, start: float) -> Outcome:
        goal = goal_spec(msg, self.frames.base)

        def invalid(reason: str) -> Outcome:
            return Outcome(Status.INVALID_GOAL, reason, 0.0, 0.0, rospy.get_time() - start)

        reason, recalled = validate_goal(goal), None
        if reason is None:
            reason, recalled = self._check_target(goal)
        if reason is not None:
            return invalid(reason)
        task = LookAtTask(goal, self.controller, self.config.task, start)
        self.claim.start(f"LookAt {goal.describe()}")
        left = self.claim.claims.wait_for_handover(GAZE_PARTS)
        if left:
            rospy.logwarn(f"look_at: {', '.join(left)} did not yield the head/eyes in time")
        # a goal sent as the robot starts comes before its first /joint_states: wait for one
        self.head.wait(self.config.joint_state_timeout_s, self.config.joint_state_wait_s)
        rate = rospy.Rate(self.config.rate_hz)
        last = rospy.get_time()
        seen_at = recalled  # (point, frame) where the target was last seen, for when it is not
        was_held = ""
        try:
            while not rospy.is_shutdown():
                now = rospy.get_time()
                dt, last = now - last, now
                if self.server.is_preempt_requested():
                    return task.preempt(now)
                head = self.head.latest(self.config.joint_state_timeout_s)
                if head is None:
                    return task.fail(Status.FAILED, f"no fresh /joint_states with "
                                     f"{self.kin.pan.name}, {self.kin.tilt.name} (last "
                                     f"{self.head.age_s():.1f} s ago); head stopped", now)
                target = remembered = None
                try:
                    target, own, frame = self._resolve(goal)
                    seen_at = (own, frame)
                except TargetUnavailable as err:
                    rospy.logwarn_throttle(2.0, f"look_at: {err}")
                    remembered = self._remembered(seen_at)
                self.claim.update()  # takes the head back if its holder's claim expired
                held_by = self.claim.held_by("head")
                if held_by != was_held:
                    rospy.loginfo(f"look_at: {held_by}: not moving the head, goal kept"
                                  if held_by else "look_at: the head is free again: resuming")
                    was_held = held_by
                tick = task.tick(now, target, head, dt, remembered, held_by)
                with self.claim.lock:  # a yield waits for this command to be out
                    if tick.command is not None and self.claim.may_command("head"):
                        self.commander.send(tick.command)
                        if self.config.drive_eyes and self.claim.may_command("eyes"):
                            self._send_eyes(*seen_at)
                if tick.outcome is not None:
                    return tick.outcome
                if tick.held or not (math.isnan(tick.pan_error) or math.isnan(tick.tilt_error)):
                    self.server.publish_feedback(
                        LookAtFeedback(pan_error=tick.pan_error, tilt_error=tick.tilt_error,
                                       held=tick.held, held_by=held_by))
                rate.sleep()
            return task.fail(Status.FAILED, "node shutting down", rospy.get_time())
        finally:
            head = self.head.latest(math.inf)
            with self.claim.lock:
                if head is not None and self.claim.may_command("head"):
                    self.commander.send(self.controller.hold(head))
                if self.config.drive_eyes and self.claim.may_command("eyes"):
                    self._pin_eyes()

    def _pin_eyes(self) -> None:
        """The eyes keep looking where they look now, in the base frame: once the goal is over
        the gaze goes with the robot, rather than the gaze manager turning the head after the
        old target (a point in map, a person's last face) as the robot drives on."""
        try:
            now = self._to_base(self.frames.gaze_target, (0.0, 0.0, 0.0))
        except TargetUnavailable:
            return
        self._send_eyes(tuple(float(v) for v in now), self.frames.base)

    def _remembered(self, seen_at: SeenAt | None) -> np.ndarray | None:
        """Where the target was last seen, in the base frame now (the robot may have moved)."""
        if seen_at is None:
            return None
        try:
            return self._to_base(seen_at[1], seen_at[0])
        except TargetUnavailable:
            return None

    def _send_eyes(self, point: tuple[float, float, float], frame: str) -> None:
        msg = PointStamped()
        msg.header.frame_id = frame
        msg.header.stamp = rospy.Time(0)  # latest transform: the eyes follow the robot's motion
        msg.point.x, msg.point.y, msg.point.z = (float(v) for v in point)
        self.eyes.publish(msg)
