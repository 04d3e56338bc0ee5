"""ROS plumbing shared by the two gaze nodes: joint states of the head, head commands, and
their claim on the head and eyes (part ownership, /robot/claims)."""

from __future__ import annotations

import math
import threading

import rospy
from sensor_msgs.msg import JointState
from spring_common.ros_ownership import PartClaims
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from gaze_control.control import HeadCommand
from gaze_control.geometry import HeadAngles, HeadKinematics
from gaze_control.head_state import LatestHead

HEAD_COMMAND_TOPIC = "/head_controller/command"
EYES_TOPIC = "/robot_face/look_at"
GAZE_PARTS = ("head", "eyes")  # the parts of /robot/ownership the gaze nodes command


class HeadState:
    """The latest pan and tilt of /joint_states (`head_state.LatestHead`, on rospy's clock)."""

    def __init__(self, kin: HeadKinematics, topic: str = "/joint_states") -> None:
        self.kin = kin
        self._head = LatestHead()
        self._sub = rospy.Subscriber(topic, JointState, self._on_joint_states, queue_size=1)

    def _on_joint_states(self, msg: JointState) -> None:
        names = list(msg.name)
        try:
            i, j = names.index(self.kin.pan.name), names.index(self.kin.tilt.name)
            pan, tilt = float(msg.position[i]), float(msg.position[j])
        except (ValueError, IndexError):
            return  # a message without the head (another publisher's joints): not ours
        if not (math.isfinite(pan) and math.isfinite(tilt)):
            rospy.logwarn_throttle(5.0, "gaze: /joint_states has a non-finite head position; "
                                        "ignored")
            return
        self._head.update(HeadAngles(pan, tilt), rospy.get_time())

    def latest(self, max_age_s: float) -> HeadAngles | None:
        """The head's angles, None if none arrived within ``max_age_s``."""
        return self._head.latest(rospy.get_time(), max_age_s)

    def wait(self, max_age_s: float, wait_s: float) -> HeadAngles | None:
        """`latest`, given up to ``wait_s`` for a fresh message (a goal as the robot starts)."""
        return self._head.wait(rospy.get_time, max_age_s, wait_s)

    def age_s(self) -> float:
        return self._head.age_s(rospy.get_time())


class HeadCommander:
    """Publishes head commands as one-point JointTrajectory messages on the head controller."""

    def __init__(self, kin: HeadKinematics, topic: str = HEAD_COMMAND_TOPIC) -> None:
        self.kin = kin
        self.pub = rospy.Publisher(topic, JointTrajectory, queue_size=1)

    def send(self, cmd: HeadCommand) -> None:
        msg = JointTrajectory()
        # start now; the stamp also orders it against another node's command that arrives later
        # (the fake ARI drops a trajectory stamped before the one it executes)
        msg.header.stamp = rospy.Time.now()
        msg.joint_names = [self.kin.pan.name, self.kin.tilt.name]
        point = JointTrajectoryPoint()
        point.positions = [cmd.pan, cmd.tilt]
        point.velocities = [cmd.pan_velocity, cmd.tilt_velocity]
        point.time_from_start = rospy.Duration.from_sec(cmd.time_from_start_s)
        msg.points = [point]
        self.pub.publish(msg)


class GazeClaim:
    """A gaze node's claim on the head and eyes, yielding at once what a higher role holds.

    While an activity is set (``start(activity)``) the node claims ``head`` and ``eyes`` on
    /robot/claims, with the parts a role of higher priority claims moved to ``yielded``; this is
    recomputed in PartClaims' ``on_change`` (the event itself: a gesture waits for the yield) and
    on each ``update()`` (a claim that expired). ``stop()`` releases both. Every command to a part
    is sent under ``lock`` after ``may_command(part)``: once the yielded claim is out, the node
    sends nothing more to that part.

    Example::

        claim = GazeClaim("gaze_manager")
        claim.start("eyes-then-head gaze")
        with claim.lock:
            if claim.may_command("head"):
                commander.send(cmd)
    """

    def __init__(self, role: str) -> None:
        self.lock = threading.RLock()
        self._activity: str | None = None
        self._ready = False  # PartClaims calls update() back while it is being built
        self.claims = PartClaims(role, on_change=self.update)
        self._ready = True

    def start(self, activity: str) -> tuple[str, ...]:
        """Claim the head and eyes for ``activity``; returns the parts yielded now."""
        with self.lock:
            self._activity = activity
            return self.update()

    def stop(self) -> None:
        with self.lock:
            self._activity = None
            self.update()

    def update(self) -> tuple[str, ...]:
        """Claim what no higher role holds, yield the rest; returns the parts yielded."""
        with self.lock:
            if not self._ready:
                return ()
            if self._activity is None:
                self.claims.release()
                return ()
            yielded = tuple(p for p in GAZE_PARTS if not self.claims.may_command(p))
            free = tuple(p for p in GAZE_PARTS if p not in yielded)
            self.claims.claim(free, self._activity, yielded)
            return yielded

    def may_command(self, part: str) -> bool:
        return self.claims.may_command(part)

    def held_by(self, part: str) -> str:
        """Why this node may not command ``part`` now ("" when it may)."""
        return self.claims.held_by(part)
