"""The gaze manager node's ROS side: /look_at in, /robot_face/look_at and the head out.

- ``/look_at`` (geometry_msgs/PointStamped): checked (finite, known frame; an empty frame is the
  robot's base) and republished on ``/robot_face/look_at`` for the eyes, unless a LookAt goal is
  active (then it is dropped with a log line: the goal owns the gaze).
- TF ``current_gaze_target`` (where the eyes look), /joint_states and the latched
  ``/gaze_control/look_at_active`` feed :class:`gaze_control.manager.GazeManager` on a timer; its
  head commands go to ``/head_controller/command``.
- ``~state`` (std_msgs/String, latched): idle | waiting | following | yielded, on every change.
"""

from __future__ import annotations

import math
import threading

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PointStamped
from spring_common.robot_model import Frames
from spring_common.ros_tf import TF_ERRORS, apply_transform
from std_msgs.msg import Bool, String

from gaze_control.config import GazeManagerNodeConfig
from gaze_control.control import HeadController
from gaze_control.geometry import HeadKinematics
from gaze_control.manager import GazeManager, ManagerState
from gaze_control.ros_common import (
    EYES_TOPIC,
    LOOK_AT_ACTIVE_TOPIC,
    HeadCommander,
    HeadState,
)


class GazeManagerNode:
    """Eyes first, then the head; yields the head to the LookAt server while a goal runs."""

    def __init__(self, config: GazeManagerNodeConfig, kin: HeadKinematics, frames: Frames,
                 tf_buffer: tf2_ros.Buffer) -> None:
        self.config = config
        self.kin = kin
        self.frames = frames
        self.tf = tf_buffer
        self.core = GazeManager(config.manager, HeadController(kin, config.controller))
        self.head = HeadState(kin)
        self.commander = HeadCommander(kin)
        self._lock = threading.Lock()
        self._look_at_active = False
        self._last_state: ManagerState | None = None
        self._last_tick = rospy.get_time()
        self.eyes = rospy.Publisher(EYES_TOPIC, PointStamped, queue_size=1)
        self.state_pub = rospy.Publisher("~state", String, queue_size=1, latch=True)
        self._subs = [
            rospy.Subscriber("/look_at", PointStamped, self._on_look_at, queue_size=1),
            rospy.Subscriber(LOOK_AT_ACTIVE_TOPIC, Bool, self._on_active, queue_size=1),
        ]
        self._timer = rospy.Timer(rospy.Duration(1.0 / config.rate_hz), self._on_timer)
        rospy.loginfo("gaze_manager: /look_at -> %s, head follows %s", EYES_TOPIC,
                      frames.gaze_target)

    def _on_active(self, msg: Bool) -> None:
        with self._lock:
            self._look_at_active = bool(msg.data)

    def _on_look_at(self, msg: PointStamped) -> None:
        p = msg.point
        if not all(math.isfinite(v) for v in (p.x, p.y, p.z)):
            rospy.logwarn_throttle(2.0, f"gaze_manager: /look_at point ({p.x}, {p.y}, {p.z}) is "
                                        "not finite; ignored")
            return
        frame = msg.header.frame_id.strip() or self.frames.base
        if not self.tf.can_transform(self.frames.base, frame, rospy.Time(0),
                                     rospy.Duration(0.2)):
            rospy.logwarn_throttle(2.0, f"gaze_manager: /look_at frame '{frame}' has no transform "
                                        f"to {self.frames.base}; ignored")
            return
        with self._lock:
            if self._look_at_active:
                rospy.loginfo_throttle(2.0, "gaze_manager: a LookAt goal owns the gaze; /look_at "
                                            "ignored until it ends")
                return
        out = PointStamped()
        out.header.frame_id = frame
        out.header.stamp = rospy.Time(0)  # latest transform: the point stays put in its frame
        out.point = msg.point
        self.eyes.publish(out)

    def _gaze_point(self) -> np.ndarray | None:
        """Where the eyes look, in the base frame; None if unknown or stale."""
        try:
            tf = self.tf.lookup_transform(self.frames.base, self.frames.gaze_target, rospy.Time(0))
        except TF_ERRORS:
            return None
        age = rospy.get_time() - tf.header.stamp.to_sec()
        if tf.header.stamp.to_sec() > 0.0 and age > self.config.gaze_timeout_s:
            return None
        point = apply_transform(tf, np.zeros(3))
        return point if np.all(np.isfinite(point)) else None

    def _on_timer(self, _event) -> None:
        now = rospy.get_time()
        dt, self._last_tick = now - self._last_tick, now
        try:
            with self._lock:
                free = not self._look_at_active
            head = self.head.latest(self.config.joint_state_timeout_s)
            if head is None:
                rospy.logwarn_throttle(5.0, "gaze_manager: no fresh /joint_states; head left alone")
                return
            tick = self.core.tick(now, self._gaze_point() if free else None, head, dt, free)
            if tick.command is not None:
                self.commander.send(tick.command)
            if tick.state != self._last_state:
                if self._last_state == ManagerState.FOLLOWING and tick.command is None and free:
                    self.commander.send(self.core.controller.hold(head))
                self._last_state = tick.state
                self.state_pub.publish(String(tick.state.value))
        except Exception as err:  # keep the node alive whatever one tick meets
            rospy.logerr_throttle(5.0, f"gaze_manager: tick failed: {err!r}")
