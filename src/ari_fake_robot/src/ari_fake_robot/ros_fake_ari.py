"""The fake ARI's ROS side: parameters in, messages converted, `Simulation` called, messages out.

Inputs: ``nav_vel`` (Twist), ``/{head,arm_left,arm_right}_controller/command``
(JointTrajectory), ``/robot_face/look_at`` (PointStamped). Outputs: TF ``map -> odom ->
base_footprint`` and ``current_gaze_target``, ``/odom``, ``/joint_states`` (all movable joints,
``rate_hz``), latched ``/map``, ``/slam/grid_map`` (robot-centric, ``local_grid_rate_hz``),
``~collision`` and ``~errors`` (std_msgs/String), the people per ROS4HRI (``people_rate_hz``)
and, at the same rate, ``~ground_truth`` (spring_nvb_msgs/SimGroundTruth: the simulation's
robot and people, their centre distances and closest approaches, for metrics).
``~people_event`` (std_msgs/String, JSON of one timeline event) drives the people while it runs.
With ``camera/enabled`` (default false), the head camera's image, CameraInfo and the ROS4HRI
2-D topics at ``camera/rate_hz`` (`ari_fake_robot.ros_camera`).

The robot and people model is `ari_fake_robot.simulation.Simulation` (ROS-free, shared with
the RL environment); this adapter keeps ROS time, the look-at frames (TF), the world timeline's
hold, collision reporting and publishing. Callbacks validate and store; timers advance the
simulation under one lock. A bad command is refused with a log line (and a message on
``~errors``); the node keeps running.
"""

from __future__ import annotations

import json
import math
import threading

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Point, PointStamped, Pose2D, TransformStamped, Twist
from nav_msgs.msg import MapMetaData, OccupancyGrid, Odometry
from sensor_msgs.msg import JointState
from spring_common.robot_model import Frames, RobotModel
from spring_common.ros_node import init_node
from spring_common.ros_robot import (
    load_base_limits,
    load_controllers,
    load_frames,
    load_robot_model,
)
from spring_common.ros_tf import TF_ERRORS, apply_transform
from spring_common.world import World, load_world
from std_msgs.msg import Empty, String
from trajectory_msgs.msg import JointTrajectory

from ari_fake_robot.config import FakeAriConfig
from ari_fake_robot.ground_truth import GroundTruth
from ari_fake_robot.joints import StaleTrajectory, TrajectoryError
from ari_fake_robot.people_params import PeopleConfig
from ari_fake_robot.simulation import Simulation, SimulationConfig, pose_matrix
from spring_nvb_msgs.msg import SimApproach, SimGroundTruth, SimPerson


def _yaw_quaternion(yaw: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def grid_message(data: np.ndarray, frame: str, stamp: rospy.Time, resolution_m: float,
                 origin_x: float, origin_y: float) -> OccupancyGrid:
    """nav_msgs/OccupancyGrid from an (H, W) array, row 0 at origin_y (row-major)."""
    msg = OccupancyGrid()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.info = MapMetaData(map_load_time=stamp, resolution=resolution_m,
                           width=int(data.shape[1]), height=int(data.shape[0]))
    msg.info.origin.position.x = origin_x
    msg.info.origin.position.y = origin_y
    msg.info.origin.orientation.w = 1.0
    msg.data = np.asarray(data, dtype=np.int8).ravel().tolist()
    return msg


def ground_truth_message(truth: GroundTruth, frame: str) -> SimGroundTruth:
    """spring_nvb_msgs/SimGroundTruth from the simulation's `GroundTruth`."""
    msg = SimGroundTruth(robot=Pose2D(*truth.robot_pose), robot_radius_m=truth.robot_radius_m)
    msg.header.stamp = rospy.Time.from_sec(truth.t_s)
    msg.header.frame_id = frame
    msg.people = [SimPerson(id=p.state.id, pose=Pose2D(p.state.x, p.state.y, p.state.yaw),
                            radius_m=p.radius_m, distance_m=p.distance_m, perceived=p.perceived)
                  for p in truth.people]
    msg.closest = [SimApproach(id=a.person_id, distance_m=a.distance_m,
                               stamp=rospy.Time.from_sec(a.t_s), robot=Point(*a.robot_xy, 0.0),
                               person=Point(*a.person_xy, 0.0), radius_m=a.person_radius_m,
                               perceived=a.perceived)
                   for a in truth.closest]
    return msg


class FakeAri:
    """Owns the publishers, subscribers and timers around one `Simulation`."""

    def __init__(self, config: FakeAriConfig, world: World, model: RobotModel, frames: Frames,
                 people_config: PeopleConfig | None = None) -> None:
        self.config = config
        self.world = world
        self.model = model
        self.frames = frames
        self.lock = threading.Lock()
        publisher_cls = self._people_publisher_class()
        self.sim = Simulation(
            SimulationConfig.from_fake_ari(config, people_config,
                                           with_people=publisher_cls is not None,
                                           controllers=load_controllers()),
            model, load_base_limits(), frames, world, seed=config.seed,
            t0_s=rospy.Time.now().to_sec())
        grid = world.occupancy()
        self._look_at: PointStamped | None = None
        self._look_at_received = 0.0
        self._tf_buffer: tf2_ros.Buffer | None = None
        self._last_collision_report = -math.inf
        self._last_collision_s = -math.inf
        self._people = self._make_people(people_config, publisher_cls)

        self.tf = tf2_ros.TransformBroadcaster()
        self.joint_pub = rospy.Publisher("/joint_states", JointState, queue_size=5)
        self.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=5)
        self.collision_pub = rospy.Publisher("~collision", String, queue_size=10)
        self.error_pub = rospy.Publisher("~errors", String, queue_size=10)
        self.map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        self.local_pub = rospy.Publisher("/slam/grid_map", OccupancyGrid, queue_size=1)
        self.map_pub.publish(grid_message(grid.data, frames.map, rospy.Time.now(),
                                          grid.resolution_m, grid.origin_x, grid.origin_y))
        rospy.Subscriber("nav_vel", Twist, self._on_twist, queue_size=1)
        for controller in self.sim.groups:
            rospy.Subscriber(f"/{controller}/command", JointTrajectory, self._on_trajectory,
                             callback_args=controller, queue_size=5)
        rospy.Subscriber("/robot_face/look_at", PointStamped, self._on_look_at, queue_size=1)
        self._timers = [
            rospy.Timer(rospy.Duration(1.0 / config.rate_hz), self._tick),
            rospy.Timer(rospy.Duration(1.0 / config.local_grid_rate_hz), self._tick_grid),
        ]
        if self._people is not None:
            self._timers.append(
                rospy.Timer(rospy.Duration(1.0 / config.people_rate_hz), self._tick_people))
        self._camera = self._make_camera()
        rospy.loginfo(f"fake ARI: world '{world.name}' ({world.source}), robot at "
                      f"{world.robot_pose}, {len(world.people)} people")

    # -- people (the people engineer's classes) --------------------------------------------
    @staticmethod
    def _people_publisher_class() -> type | None:
        try:
            from ari_fake_robot.ros_people_publisher import PeoplePublisher
        except ImportError as err:  # no hri_msgs: run without people
            rospy.logwarn(f"fake ARI: no people simulation ({err}); running without people")
            return None
        return PeoplePublisher

    def _make_people(self, people_config: PeopleConfig | None, publisher_cls: type | None):
        if publisher_cls is None:
            return None
        cfg = people_config if people_config is not None else PeopleConfig()
        publisher = publisher_cls(cfg.publisher, reference_frame=self.frames.map)
        self._people_t = rospy.Time.now().to_sec()
        self._people_t0 = self._people_t  # the world timeline's t = 0
        self._perception_t0 = self._people_t  # the perception's clock, never reset
        self._timeline_held = self.config.hold_timeline
        self.truth_pub = rospy.Publisher("~ground_truth", SimGroundTruth, queue_size=5)
        rospy.Subscriber("~people_event", String, self._on_people_event, queue_size=20)
        if self._timeline_held:
            rospy.Subscriber("~start_timeline", Empty, self._on_start_timeline, queue_size=1)
            rospy.loginfo("fake ARI: the world's timeline waits for ~start_timeline")
        return publisher

    def _make_camera(self):
        """The head camera's publisher and timer, when ``camera/enabled`` (needs the people)."""
        params = self.config.camera
        if not params.enabled:
            return None
        if self._people is None:
            rospy.logwarn("fake ARI: camera/enabled but no people simulation: no camera")
            return None
        from ari_fake_robot.ros_camera import CameraPublisher

        publisher = CameraPublisher(params, self.frames.camera_optical)
        self._timers.append(rospy.Timer(rospy.Duration(1.0 / params.rate_hz), self._tick_camera))
        rospy.loginfo(f"fake ARI: head camera {params.width_px}x{params.height_px} at "
                      f"{params.rate_hz:g} Hz on {params.topic_ns}/image_raw")
        return publisher

    def _tick_camera(self, event: rospy.timer.TimerEvent) -> None:
        """Renders outside the lock from a snapshot: the optical frame, the synced people."""
        stamp = rospy.Time.now()
        with self.lock:
            camera = self.sim.camera_optical_in_map()
            people = self.sim.synced_people
            tracks = list(self.sim.perceived)
        try:
            self._camera.publish(stamp, self.sim.camera_frame(camera, people), tracks)
        except Exception as err:  # noqa: BLE001 - a camera bug must not stop the robot
            rospy.logerr_throttle(5.0, f"fake ARI: head camera failed: {err!r}")

    def _on_start_timeline(self, _msg: Empty) -> None:
        with self.lock:
            if self._timeline_held:
                self._timeline_held = False
                self._people_t0 = rospy.Time.now().to_sec()
                rospy.loginfo("fake ARI: the world's timeline starts now (t = 0)")

    def _on_people_event(self, msg: String) -> None:
        """One timeline event as JSON (``{"type": "say", "person": "p2", "text": "..."}``),
        applied at the next people step; a malformed one is refused, naming what is wrong."""
        try:
            event = self.world.parse_event(json.loads(msg.data), source="~people_event")
            self.sim.people.push(event)
        except (ValueError, TypeError, AttributeError) as err:  # JSON, WorldError, no people
            self.refuse(f"~people_event: refused {msg.data[:80]!r}: {err}")

    # -- callbacks: validate and store ------------------------------------------------------
    def refuse(self, message: str) -> None:
        """A refused input: an error log (throttled per text) and a message on ~errors."""
        rospy.logerr_throttle_identical(2.0, f"fake ARI: {message}")
        self.error_pub.publish(String(data=message))

    def _on_twist(self, msg: Twist) -> None:
        v, w = msg.linear.x, msg.angular.z
        now = rospy.Time.now().to_sec()
        with self.lock:
            try:
                self.sim.base.command(now, v, w)
            except ValueError:
                self.sim.base.stop()
                self.refuse(f"nav_vel: refused a non-finite Twist (linear.x={v}, "
                            f"angular.z={w}); the base stops")

    def _on_trajectory(self, msg: JointTrajectory, controller: str) -> None:
        now = rospy.Time.now().to_sec()
        points = [(p.time_from_start.to_sec(), list(p.positions)) for p in msg.points]
        stamp = msg.header.stamp.to_sec() if not msg.header.stamp.is_zero() else None
        with self.lock:
            try:
                report = self.sim.command_joints(controller, msg.joint_names, points, t_s=now,
                                                 start_s=stamp)
            except StaleTrajectory as err:
                caller = msg._connection_header.get("callerid", "?")
                rospy.loginfo(f"fake ARI: /{controller}/command from {caller}: {err}")
                return
            except TrajectoryError as err:
                self.refuse(f"/{controller}/command: refused trajectory: {err}")
                return
        for warning in report.warnings:
            rospy.logwarn(f"fake ARI: /{controller}/command: {warning}")

    def _on_look_at(self, msg: PointStamped) -> None:
        p = msg.point
        if not all(math.isfinite(v) for v in (p.x, p.y, p.z)):
            self.refuse(f"/robot_face/look_at: refused a non-finite point ({p.x}, {p.y}, {p.z})")
            return
        with self.lock:
            self._look_at = msg
            self._look_at_received = rospy.Time.now().to_sec()

    # -- geometry ----------------------------------------------------------------------------
    def _target_in_map(self, msg: PointStamped) -> np.ndarray | None:
        p = np.array([msg.point.x, msg.point.y, msg.point.z, 1.0])
        frame = msg.header.frame_id.lstrip("/") or self.frames.map
        if frame == self.frames.map:
            return p[:3]
        if frame == self.frames.odom:
            return (pose_matrix(*self.sim.base.map_to_odom) @ p)[:3]
        if frame == self.frames.base or frame in {j.child for j in self.model.joints.values()}:
            return (self.sim.link_in_map(frame) @ p)[:3]
        if self._tf_buffer is None:
            self._tf_buffer = tf2_ros.Buffer(rospy.Duration(5.0))
            self._tf_listener = tf2_ros.TransformListener(self._tf_buffer)
        try:
            tf = self._tf_buffer.lookup_transform(self.frames.map, frame, rospy.Time(0))
            return apply_transform(tf, p[:3])
        except (ValueError, *TF_ERRORS) as err:
            rospy.logwarn_throttle(2.0, f"fake ARI: /robot_face/look_at frame '{frame}': {err}")
            return None

    # -- timers --------------------------------------------------------------------------------
    def _tick(self, event: rospy.timer.TimerEvent) -> None:
        stamp = rospy.Time.now()
        now = stamp.to_sec()
        with self.lock:
            collisions, dt = self.sim.advance_robot(now)
            self.sim.step_eyes(dt, self._look_target(now))
            self._report_collisions(collisions, now)
            self._publish_state(stamp)

    def _look_target(self, now: float) -> np.ndarray | None:
        """The last /robot_face/look_at point in map, unless timed out or unresolvable."""
        timeout = self.config.look_at_timeout_s
        if self._look_at is not None and (timeout <= 0 or now - self._look_at_received <= timeout):
            return self._target_in_map(self._look_at)
        return None

    def _report_collisions(self, collisions: list, now: float) -> None:
        """~collision and a log line when a collision starts, then at most once a period."""
        if not collisions:
            return
        fresh = now - self._last_collision_s > 0.5
        self._last_collision_s = now
        if fresh or now - self._last_collision_report >= self.config.collision_report_period_s:
            text = collisions[-1].describe()
            self.collision_pub.publish(String(data=text))
            rospy.logwarn(f"fake ARI: {text}")
            self._last_collision_report = now

    def _publish_state(self, stamp: rospy.Time) -> None:
        base = self.sim.base
        f = self.frames
        js = JointState()
        js.header.stamp = stamp
        js.name = list(self.sim.wheel_names)
        js.position = list(base.wheel_positions)
        js.velocity = list(base.wheel_velocities)
        for group in self.sim.groups.values():
            js.name += group.joint_names
            js.position += group.positions.tolist()
            js.velocity += group.velocities.tolist()
        self.joint_pub.publish(js)

        ox, oy, oth = base.odom_pose
        mx, my, mth = base.map_to_odom
        gaze = self.sim.eyes.gaze_point()
        tfs = [self._transform(stamp, f.map, f.odom, (mx, my, 0.0), _yaw_quaternion(mth)),
               self._transform(stamp, f.odom, f.base, (ox, oy, 0.0), _yaw_quaternion(oth)),
               self._transform(stamp, f.eyes, f.gaze_target, gaze, (0.0, 0.0, 0.0, 1.0))]
        self.tf.sendTransform(tfs)

        odom = Odometry()
        odom.header.stamp = stamp
        odom.header.frame_id = f.odom
        odom.child_frame_id = f.base
        odom.pose.pose.position.x, odom.pose.pose.position.y = ox, oy
        q = _yaw_quaternion(oth)
        o = odom.pose.pose.orientation
        o.x, o.y, o.z, o.w = q
        odom.twist.twist.linear.x, odom.twist.twist.angular.z = base.velocity
        self.odom_pub.publish(odom)

    @staticmethod
    def _transform(stamp, parent, child, xyz, quat) -> TransformStamped:
        t = TransformStamped()
        t.header.stamp = stamp
        t.header.frame_id = parent
        t.child_frame_id = child
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
        r = t.transform.rotation
        r.x, r.y, r.z, r.w = quat
        return t

    def _tick_people(self, event: rospy.timer.TimerEvent) -> None:
        stamp = rospy.Time.now()
        now = stamp.to_sec()
        publisher = self._people
        with self.lock:
            robot = self.sim.base.pose
            camera_pose = self.sim.camera_pose()
            held, t0 = self._timeline_held, self._people_t0
        dt = 0.0 if held else min(max(now - self._people_t, 0.0), 0.5)
        self._people_t = now
        t_world = 0.0 if held else now - t0
        people = self.sim.people
        try:
            obs = self.sim.step_people(t_world, dt, now - self._perception_t0, robot[:2],
                                       camera_pose)
            publisher.publish(stamp, obs, people.groups(), people.pop_speech())
        except Exception as err:  # noqa: BLE001 - a people bug must not stop the robot
            if rospy.is_shutdown():
                return  # the node's topics close under a last tick: nothing failed
            rospy.logerr_throttle(5.0, f"fake ARI: people simulation failed: {err!r}")
            return
        with self.lock:
            self.sim.sync_people()
            truth = self.sim.ground_truth()
        self.truth_pub.publish(ground_truth_message(truth, self.frames.map))

    def _tick_grid(self, event: rospy.timer.TimerEvent) -> None:
        stamp = rospy.Time.now()
        with self.lock:
            pose = self.sim.base.pose
            xy, radii = self.sim.base.people_discs
        data = self.sim.local_grid_sensor.compute(pose, xy, radii)
        cfg = self.config.local_grid
        self.local_pub.publish(grid_message(data, self.frames.base, stamp, cfg.resolution_m,
                                            cfg.origin, cfg.origin))

    def shutdown(self) -> None:
        for timer in self._timers:
            timer.shutdown()
        if self._people is not None:
            self._people.close()
        if self._camera is not None:
            self._camera.close()


def main() -> None:
    """Node entry: read parameters, load the world and the robot, build, spin."""
    init_node("fake_ari")
    try:
        config = FakeAriConfig.from_params(rospy.get_param("~", {}))
        world = load_world(config.world_file)
        model = load_robot_model()
        frames = load_frames()
        people_config = None
        try:
            from ari_fake_robot.people_params import PeopleConfig
            people_config = PeopleConfig.from_params(rospy.get_param("~people", {}))
        except ImportError:
            pass
        node = FakeAri(config, world, model, frames, people_config)
    except (ValueError, RuntimeError, OSError) as err:
        rospy.logfatal(f"fake ARI cannot start: {err}")
        raise SystemExit(1) from err
    rospy.on_shutdown(node.shutdown)
    rospy.spin()
