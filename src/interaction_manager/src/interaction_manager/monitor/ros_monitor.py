"""The monitor's ROS side: reads the stack into a MonitorState and serves it (see server.py).

Inputs (all optional: what is absent is shown as absent, never invented):
    /map (nav_msgs/OccupancyGrid, latched)              -> "map"
    TF map -> base_footprint, map -> current_gaze_target -> "scene" robot, gaze (frames from
                                                           /robot/frames/*)
    ROS4HRI people and groups (PeopleListener)          -> "scene" people, groups
    navigation goal and path (config: nav_goal_topic, nav_path_topic)      -> "scene" goal, path
    /humans/voices/<id>/speech of tracked people        -> "conversation" heard
    the interaction manager's topics and services       -> "planner", "conversation", overrides

The robot's radius comes from the robot description (/robot_description), when it is loaded.
"""

from __future__ import annotations

import math
import secrets
import threading
import time
from pathlib import Path

import rospkg
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Path as PathMsg

from interaction_manager.monitor.config import MonitorConfig
from interaction_manager.monitor.overrides import Overrides
from interaction_manager.monitor.server import MonitorServer
from interaction_manager.monitor.state import MonitorState
from interaction_manager.monitor.views import map_view, push_newest, scene_view
from spring_common.robot_model import RobotModel
from spring_common.ros_people import PeopleListener
from spring_common.ros_robot import load_frames

_TF_ERRORS = (tf2_ros.LookupException, tf2_ros.ConnectivityException,
              tf2_ros.ExtrapolationException, tf2_ros.InvalidArgumentException)


def _yaw(q) -> float:  # noqa: ANN001 - geometry_msgs/Quaternion
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def web_root() -> Path:
    """The page's folder: <interaction_manager>/web."""
    return Path(rospkg.RosPack().get_path("interaction_manager")) / "web"


class MonitorNode:
    """Owns the subscribers, the scene timer and the HTTP server of the monitor."""

    def __init__(self, config: MonitorConfig) -> None:
        if not config.token:
            config = MonitorConfig(**{**config.__dict__, "token": secrets.token_urlsafe(12)})
        self.config = config
        self.frames = load_frames()
        self.state = MonitorState()
        self.overrides = Overrides(self.state, max_log=config.max_overrides)
        for name in Overrides.NAMES:
            self.overrides.set_handler(name, None, "the interaction manager is not connected")
        self._lock = threading.Lock()
        self._goal: tuple[float, float, float] | None = None
        self._path: list[tuple[float, float]] = []
        self._robot_radius_m: float | None = None
        self.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(10.0))
        self._tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.people = PeopleListener(self.tf_buffer, reference_frame=self.frames.map)
        self.people.on_speech(self._on_heard)
        self._subs = [
            rospy.Subscriber("/map", OccupancyGrid, self._on_map, queue_size=1),
            rospy.Subscriber(config.nav_goal_topic, PoseStamped, self._on_goal, queue_size=1),
            rospy.Subscriber(config.nav_path_topic, PathMsg, self._on_path, queue_size=1),
        ]
        self.server = MonitorServer(config, self.state, self.overrides, web_root(),
                                    log=rospy.loginfo).start()
        self._timer = rospy.Timer(rospy.Duration(1.0 / config.scene_rate_hz), self._on_scene_timer)

    @property
    def url(self) -> str:
        return self.server.url

    def close(self) -> None:
        self._timer.shutdown()
        for s in self._subs:
            s.unregister()
        self.people.close()
        self.server.stop()

    # ---- inputs ------------------------------------------------------------------------------
    def _on_map(self, msg: OccupancyGrid) -> None:
        info = msg.info
        try:
            view = map_view(info.width, info.height, info.resolution,
                            (info.origin.position.x, info.origin.position.y,
                             _yaw(info.origin.orientation)), msg.data)
        except ValueError as err:
            rospy.logwarn_throttle(10.0, f"monitor: ignored a malformed /map: {err}")
            return
        self.state.set("map", view)

    def _on_goal(self, msg: PoseStamped) -> None:
        p = msg.pose.position
        with self._lock:
            self._goal = (p.x, p.y, _yaw(msg.pose.orientation))

    def _on_path(self, msg: PathMsg) -> None:
        with self._lock:
            self._path = [(ps.pose.position.x, ps.pose.position.y) for ps in msg.poses]
            if not msg.poses:
                self._goal = None

    def _on_heard(self, person_id: str, text: str) -> None:
        item = {"time": round(time.time(), 3), "person": person_id, "text": text}
        self.state.update("conversation", lambda c: {
            **c, "heard": push_newest(c["heard"], item, self.config.max_utterances)})

    # ---- scene -------------------------------------------------------------------------------
    def _lookup(self, child: str) -> tuple[object | None, str]:
        """The transform map -> child if fresh, else (None, why)."""
        try:
            tf = self.tf_buffer.lookup_transform(self.frames.map, child, rospy.Time(0))
        except _TF_ERRORS as err:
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
            robot = (tf.translation.x, tf.translation.y, _yaw(tf.rotation))
        tf, why = self._lookup(self.frames.gaze_target)
        if tf is not None:
            gaze = (tf.translation.x, tf.translation.y, tf.translation.z)
        with self._lock:
            goal, path = self._goal, list(self._path)
        self.state.set("scene", scene_view(
            robot, self._robot_radius(), gaze, self.people.persons().values(),
            self.people.groups(), goal=goal, path=path, errors=errors, frame=self.frames.map))
