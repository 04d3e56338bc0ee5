"""The gaze manager node's ROS side: /look_at in, /robot_face/look_at and the head out.

- Part ownership (role ``gaze_manager``, the lowest for head and eyes in /robot/ownership): it
  claims ``head`` and ``eyes`` on /robot/claims; when a higher role (a LookAt goal, a gesture)
  claims one, it stops commanding it at once and republishes its claim with the part in
  ``yielded`` (in the claims' ``on_change``: event-driven, the gesture waits for it), and takes
  it back when that claim ends (see :class:`gaze_control.ros_common.GazeClaim`).
- ``/look_at`` (geometry_msgs/PointStamped): checked (finite, known frame; an empty frame is the
  robot's base) and republished on ``/robot_face/look_at`` for the eyes, unless a higher role
  holds the eyes (then it is dropped with a log line).
- TF ``current_gaze_target`` (where the eyes look) and /joint_states feed
  :class:`gaze_control.manager.GazeManager` on a timer; its head commands go to
  ``/head_controller/command`` while the head is this node's.
- ``~state`` (std_msgs/String, latched): idle | waiting | following | yielded: <why>, e.g.
  ``yielded: head held by gesture (/gesture_server: gesture 'nod')``, on every change.
"""

from __future__ import annotations

import math

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PointStamped
from spring_common.robot_model import Frames
from spring_common.ros_tf import TF_ERRORS, apply_transform
from std_msgs.msg import String

from gaze_control.config import GazeManagerNodeConfig
from gaze_control.control import HeadController
from gaze_control.geometry import HeadKinematics
from gaze_control.manager import GazeManager, ManagerState
from gaze_control.ros_common import EYES_TOPIC, GazeClaim, HeadCommander, HeadState

ROLE = "gaze_manager"
ACTIVITY = "eyes-then-head gaze"


class GazeManagerNode:
    """Eyes first, then the head; yields head and eyes to the higher roles (LookAt, gesture)."""

    def __init__(self, config: GazeManagerNodeConfig, kin: HeadKinematics, frames: Frames,
                 tf_buffer: tf2_ros.Buffer) -> None:
        self.config = config
        self.kin = kin
        self.frames = frames
        self.tf = tf_buffer
        self.core = GazeManager(config.manager, HeadController(kin, config.controller))
        self.head = HeadState(kin)
        self.commander = HeadCommander(kin)
        self._last_state: ManagerState | None = None
        self._last_state_text = ""
        self._last_tick = rospy.get_time()
        self.eyes = rospy.Publisher(EYES_TOPIC, PointStamped, queue_size=1)
        self.state_pub = rospy.Publisher("~state", String, queue_size=1, latch=True)
        self.claim = GazeClaim(ROLE)
        self.claim.start(ACTIVITY)
        self._sub = rospy.Subscriber("/look_at", PointStamped, self._on_look_at, queue_size=1)
        self._timer = rospy.Timer(rospy.Duration(1.0 / config.rate_hz), self._on_timer)
        rospy.loginfo("gaze_manager: /look_at -> %s, head follows %s", EYES_TOPIC,
                      frames.gaze_target)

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
        out = PointStamped()
        out.header.frame_id = frame
        out.header.stamp = rospy.Time(0)  # latest transform: the point stays put in its frame
        out.point = msg.point
        with self.claim.lock:
            if self.claim.may_command("eyes"):
                self.eyes.publish(out)
                return
            why = self.claim.held_by("eyes")
        rospy.loginfo_throttle(2.0, f"gaze_manager: /look_at ignored: {why}")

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
            head = self.head.latest(self.config.joint_state_timeout_s)
            if head is None:
                rospy.logwarn_throttle(5.0, "gaze_manager: no fresh /joint_states; head left alone")
                return
            gaze = self._gaze_point()
            self.claim.update()  # takes a part back whose holder's claim expired
            with self.claim.lock:  # a yield waits for this tick's command to be out
                free = self.claim.may_command("head")
                tick = self.core.tick(now, gaze if free else None, head, dt, free)
                if tick.command is not None:
                    self.commander.send(tick.command)
                if (tick.state != self._last_state and free and tick.command is None
                        and self._last_state == ManagerState.FOLLOWING):
                    self.commander.send(self.core.controller.hold(head))
                why = "" if free else self.claim.held_by("head")
            self._last_state = tick.state
            text = f"{tick.state.value}: {why}" if why else tick.state.value
            if text != self._last_state_text:
                self._last_state_text = text
                self.state_pub.publish(String(text))
        except Exception as err:  # keep the node alive whatever one tick meets
            rospy.logerr_throttle(5.0, f"gaze_manager: tick failed: {err!r}")
