"""ROS plumbing shared by the two gaze nodes: joint states of the head, head commands."""

from __future__ import annotations

import math
import threading

import rospy
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from gaze_control.control import HeadCommand
from gaze_control.geometry import HeadAngles, HeadKinematics

HEAD_COMMAND_TOPIC = "/head_controller/command"
EYES_TOPIC = "/robot_face/look_at"
# latched std_msgs/Bool: True while a LookAt goal owns the head (the gaze manager yields)
LOOK_AT_ACTIVE_TOPIC = "/gaze_control/look_at_active"


class HeadState:
    """The latest pan and tilt of /joint_states, with its age (callbacks store, loops read)."""

    def __init__(self, kin: HeadKinematics, topic: str = "/joint_states") -> None:
        self.kin = kin
        self._lock = threading.Lock()
        self._angles: HeadAngles | None = None
        self._stamp = -math.inf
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
        with self._lock:
            self._angles = HeadAngles(pan, tilt)
            self._stamp = rospy.get_time()

    def latest(self, max_age_s: float) -> HeadAngles | None:
        """The head's angles, None if none arrived within ``max_age_s``."""
        with self._lock:
            if self._angles is None or rospy.get_time() - self._stamp > max_age_s:
                return None
            return self._angles

    def age_s(self) -> float:
        with self._lock:
            return rospy.get_time() - self._stamp


class HeadCommander:
    """Publishes head commands as one-point JointTrajectory messages on the head controller."""

    def __init__(self, kin: HeadKinematics, topic: str = HEAD_COMMAND_TOPIC) -> None:
        self.kin = kin
        self.pub = rospy.Publisher(topic, JointTrajectory, queue_size=1)

    def send(self, cmd: HeadCommand) -> None:
        msg = JointTrajectory()
        msg.header.stamp = rospy.Time(0)  # start now (when received)
        msg.joint_names = [self.kin.pan.name, self.kin.tilt.name]
        point = JointTrajectoryPoint()
        point.positions = [cmd.pan, cmd.tilt]
        point.velocities = [cmd.pan_velocity, cmd.tilt_velocity]
        point.time_from_start = rospy.Duration.from_sec(cmd.time_from_start_s)
        msg.points = [point]
        self.pub.publish(msg)
