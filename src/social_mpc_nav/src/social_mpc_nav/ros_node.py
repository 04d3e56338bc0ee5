"""The ROS side of the social navigation: params in, messages converted, the navigator called.

Inputs: TF ``map -> base_footprint`` (robot pose), latched ``/map`` (global path, static
obstacles), ``/slam/grid_map`` (robot-centric local grid: dynamic obstacles), people and groups
through ``spring_common.ros_people.PeopleListener``. Outputs: ``nav_vel`` (Twist, ``rate_hz``,
zero when idle), the action server ``/behaviour/navigate`` (spring_nvb_msgs/Navigate), the
``/slam/*`` maps (``map_rate_hz``), and for monitors the current goal ``~goal`` (PoseStamped) and
global path ``~path`` (nav_msgs/Path, empty when no goal runs), both latched.

Callbacks only store messages; the map timer rebuilds the obstacle cost; the action's execute
thread runs the control loop. Errors in a goal abort it with a message; the node keeps running.

The local controller is injected (``make_controller``, default the social MPC), so that another
controller (``rl_nav``'s policy) serves the same action with this very node: `serve` builds and
spins it under whatever name ``init_node`` gave.
"""

from __future__ import annotations

import math
import threading
import traceback
from collections.abc import Callable, Mapping

import actionlib
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Pose2D, PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Path
from spring_common.people import Posture
from spring_common.ros_action import end_goal, start_server
from spring_common.ros_node import init_node
from spring_common.ros_ownership import PartClaims
from spring_common.ros_people import PeopleListener
from spring_common.ros_robot import load_base_limits, load_frames, load_robot_model
from spring_common.ros_tf import TF_ERRORS, lookup_pose2d, yaw_of

from social_mpc_nav import maps, social
from social_mpc_nav.config import NavConfig, RobotBounds
from social_mpc_nav.grid import Grid, occupied_mask
from social_mpc_nav.local_control import LocalController, MpcController
from social_mpc_nav.navigator import (
    Goal,
    Mode,
    Navigator,
    Observation,
    Outcome,
    Status,
    Target,
    describe_goal,
)
from social_mpc_nav.social import PersonState
from spring_nvb_msgs.msg import NavigateAction, NavigateFeedback, NavigateGoal, NavigateResult

MAP_TOPICS = maps.MAP_NAMES


def grid_from_msg(msg: OccupancyGrid) -> tuple[Grid, float]:
    """The message's cells as a Grid in its own frame (origin yaw returned apart), int values."""
    info = msg.info
    if info.width * info.height != len(msg.data) or info.resolution <= 0:
        raise ValueError(f"malformed OccupancyGrid: {info.width}x{info.height} cells, "
                         f"{len(msg.data)} values, resolution {info.resolution}")
    data = np.asarray(msg.data, dtype=np.int16).reshape(info.height, info.width)
    o = info.origin
    return Grid(data, o.position.x, o.position.y, info.resolution), yaw_of(o.orientation)


def grid_to_msg(grid: Grid, values: np.ndarray, frame: str, stamp) -> OccupancyGrid:
    msg = OccupancyGrid()
    msg.header.frame_id = frame
    msg.header.stamp = stamp
    msg.info.map_load_time = stamp
    msg.info.resolution = grid.resolution_m
    msg.info.height, msg.info.width = values.shape
    msg.info.origin.position.x = grid.origin_x
    msg.info.origin.position.y = grid.origin_y
    msg.info.origin.orientation.w = 1.0
    msg.data = np.clip(np.rint(values), -1, 100).astype(np.int8).ravel().tolist()
    return msg


ControllerFactory = Callable[[NavConfig, RobotBounds, Mapping], LocalController]


def mpc_controller(config: NavConfig, bounds: RobotBounds, _params: Mapping) -> MpcController:
    """The default ``make_controller``: the social MPC."""
    return MpcController(config, bounds)


class SocialMpcNode:
    """Owns the subscribers, publishers, the action server and the `Navigator`.

    ``make_controller(config, bounds, params)`` builds the local controller from the node's
    configuration and its private parameters (``params``, the raw ``~`` mapping, for the
    controller's own keys); it may raise ValueError naming a bad parameter.
    """

    def __init__(self, make_controller: ControllerFactory = mpc_controller) -> None:
        params = rospy.get_param("~", {})
        self.cfg = NavConfig.from_params({k: v for k, v in params.items() if isinstance(v, dict)})
        model = load_robot_model()
        self.bounds = RobotBounds.from_robot(load_base_limits(), model.base_radius_m)
        self.frames = load_frames()
        self.name = rospy.get_name().lstrip("/")
        self.navigator = Navigator(self.cfg, self.bounds,
                                   make_controller(self.cfg, self.bounds, params))
        # this node is the role "navigation" of /robot/ownership and drives the base (nav_vel);
        # raises ValueError (the node stops naming it) when /robot/ownership is not loaded
        self.claims = PartClaims("navigation")
        self.lock = threading.Lock()
        self.nav_lock = threading.Lock()  # the idle timer's observations vs a goal's start
        self.static_mask: Grid | None = None
        self.static_cost: Grid | None = None
        self.obstacles: Grid | None = None
        self.local_msg: OccupancyGrid | None = None
        self.active = False
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.people = PeopleListener(self.tf_buffer, self.frames.map,
                                     stale_after_s=self.cfg.node.person_timeout_s)
        self.cmd_pub = rospy.Publisher("nav_vel", Twist, queue_size=1)
        self.map_pubs = {name: rospy.Publisher(f"/slam/{name}", OccupancyGrid, queue_size=1,
                                               latch=True) for name in MAP_TOPICS}
        self.goal_pub = rospy.Publisher("~goal", PoseStamped, queue_size=1, latch=True)
        self.path_pub = rospy.Publisher("~path", Path, queue_size=1, latch=True)
        self._shown: tuple = (None, None)  # (final pose, path) last published
        rospy.Subscriber("/map", OccupancyGrid, self._on_map, queue_size=1)
        rospy.Subscriber("/slam/grid_map", OccupancyGrid, self._on_local, queue_size=1)
        self.navigator.controller.warm_up()
        self.server = actionlib.SimpleActionServer("/behaviour/navigate", NavigateAction,
                                                   execute_cb=self._execute, auto_start=False)
        start_server(self.server)
        rospy.Timer(rospy.Duration(1.0 / self.cfg.node.map_rate_hz), self._on_map_timer)
        rospy.Timer(rospy.Duration(1.0 / self.cfg.node.rate_hz), self._on_idle_timer)
        b = self.bounds
        rospy.loginfo(f"{self.name}: ready ({self.navigator.controller.name}, base radius "
                      f"{b.radius_m:.2f} m, v in [{b.v_min}, {b.v_max}])")

    # -- inputs ----------------------------------------------------------------------------
    def _on_map(self, msg: OccupancyGrid) -> None:
        try:
            grid, yaw = grid_from_msg(msg)
            if abs(yaw) > 1e-6 or (msg.header.frame_id or self.frames.map) != self.frames.map:
                raise ValueError(f"/map must be axis-aligned in '{self.frames.map}' "
                                 f"(frame '{msg.header.frame_id}', yaw {yaw:.3f})")
        except ValueError as err:
            rospy.logerr_throttle(5.0, f"{self.name}: ignoring /map: {err}")
            return
        mask = Grid(occupied_mask(grid.data), grid.origin_x, grid.origin_y, grid.resolution_m)
        cost = maps.static_obstacles(mask, self.margin_m)
        with self.lock:
            self.static_mask, self.static_cost, self.obstacles = mask, cost, cost
        dilated = maps.dilated(mask, self.bounds.radius_m)
        self.map_pubs["global_map"].publish(grid_to_msg(mask, 100.0 * dilated.data,
                                                        self.frames.map, rospy.Time.now()))
        rospy.loginfo(f"{self.name}: map {grid.data.shape[1]}x{grid.data.shape[0]} at "
                      f"{grid.resolution_m:.3f} m")

    def _on_local(self, msg: OccupancyGrid) -> None:
        self.local_msg = msg

    def robot_pose(self) -> tuple[float, float, float] | None:
        """map -> base_footprint, None if missing or older than ``tf_timeout_s``."""
        return lookup_pose2d(
            self.tf_buffer, self.frames.map, self.frames.base, self.cfg.node.tf_timeout_s
        )

    def observe(self) -> Observation:
        persons = self.people.persons()
        people = {pid: PersonState(p.x, p.y, p.yaw, p.vx, p.vy, p.omega,
                                   p.posture == Posture.SITTING, pid)
                  for pid, p in persons.items()
                  if all(math.isfinite(v) for v in (p.x, p.y, p.yaw, p.vx, p.vy, p.omega))}
        groups = {g: tuple(m) for g, m in self.people.groups().items()}
        with self.lock:
            mask, obstacles = self.static_mask, self.obstacles
        return Observation(rospy.get_time(), self.robot_pose(), people, groups, mask, obstacles)

    # -- maps --------------------------------------------------------------------------------
    @property
    def margin_m(self) -> float:
        """The obstacle margin r of F_obs: base radius + inflation (m)."""
        return self.bounds.radius_m + self.cfg.mpc.inflation_m

    def _dynamic(self, like: Grid, robot, people) -> np.ndarray:
        """Occupied cells of the fresh /slam/grid_map on ``like``'s cells (people removed: the
        social cost handles them, with their motion)."""
        msg = self.local_msg
        if msg is None or robot is None:
            return np.zeros(like.shape, bool)
        if (rospy.Time.now() - msg.header.stamp).to_sec() > self.cfg.node.local_map_timeout_s:
            return np.zeros(like.shape, bool)
        try:
            local, yaw0 = grid_from_msg(msg)
            frame = msg.header.frame_id or self.frames.base
            t = self.tf_buffer.lookup_transform(self.frames.map, frame, rospy.Time(0))
        except (ValueError, *TF_ERRORS) as err:
            rospy.logwarn_throttle(5.0, f"{self.name}: ignoring /slam/grid_map: {err}")
            return np.zeros(like.shape, bool)
        tr = t.transform
        fx, fy, fyaw = tr.translation.x, tr.translation.y, yaw_of(tr.rotation)
        c, s = math.cos(fyaw), math.sin(fyaw)
        # pose in map of the local grid's origin frame (origin rotation yaw0 folded in)
        local = Grid(local.data, 0.0, 0.0, local.resolution_m)
        ox = fx + c * msg.info.origin.position.x - s * msg.info.origin.position.y
        oy = fy + s * msg.info.origin.position.x + c * msg.info.origin.position.y
        return maps.dynamic_obstacles(local, (ox, oy, fyaw + yaw0), like, people.values())

    def _on_map_timer(self, _event) -> None:
        try:
            self._update_maps()
        except Exception as err:  # noqa: BLE001 - a map update must never kill the node
            rospy.logerr_throttle(5.0, f"{self.name}: map update failed: {err}")

    def _update_maps(self) -> None:
        """The MPC's obstacle cost (static and dynamic obstacles) and the /slam/* maps."""
        with self.lock:
            mask, static_cost = self.static_mask, self.static_cost
        robot = self.robot_pose()
        if mask is None or robot is None:
            return
        obs = self.observe()
        win_mask = maps.map_window(mask, robot[0], robot[1], self.cfg.mpc.window_m)
        dyn = self._dynamic(win_mask, robot, obs.people)
        obstacles = maps.mpc_obstacles(static_cost, win_mask, dyn, self.margin_m)
        with self.lock:
            self.obstacles = obstacles
        self._publish_maps(robot, win_mask, dyn, obstacles, obs)

    def _publish_maps(self, robot, win_mask: Grid, dyn: np.ndarray, obstacles: Grid,
                      obs: Observation) -> None:
        if not any(p.get_num_connections() for p in self.map_pubs.values()):
            return
        # the people and groups of the MPC's latest problem (those it optimised against, as it
        # packed them) while a goal runs, else everyone tracked now
        problem = self.navigator.last_problem if self.active else None
        if problem is not None:
            people, groups = problem.people, problem.groups
        else:
            people = social.pack_people(list(obs.people.values()), max(len(obs.people), 1),
                                        self.cfg.social.sitting_scale)
            groups = social.pack_groups(self.navigator._all_groups(obs),
                                        max(len(obs.groups), 1),
                                        self.cfg.social.group_sigma_scale)
        reach = self.cfg.modes.intimate_radius_m + self.margin_m  # the MPC's intimate disks
        local = maps.local_maps(robot, win_mask, dyn, obstacles, people, groups,
                                self.cfg.social, self.bounds.radius_m, self.margin_m, reach,
                                self.cfg.node.local_map_size_m)
        stamp, frame = rospy.Time.now(), self.frames.map
        for name, grid in local.items():
            self.map_pubs[name].publish(grid_to_msg(grid, grid.data, frame, stamp))

    # -- outputs -----------------------------------------------------------------------------
    def publish_cmd(self, v: float, w: float) -> bool:
        """Publish on nav_vel; a non-finite command is never sent: zero instead, and False
        (the caller aborts the goal)."""
        ok = math.isfinite(v) and math.isfinite(w)
        if not ok:
            rospy.logerr_throttle(1.0, f"{self.name}: non-finite command (v={v}, omega={w}): "
                                  "sending zero instead")
            v, w = 0.0, 0.0
        msg = Twist()
        msg.linear.x, msg.angular.z = v, w
        self.cmd_pub.publish(msg)
        return ok

    def _first_observation(self) -> Observation:
        """A goal's first observation, given up to ``stale_abort_s`` for the map and the robot's
        pose: a goal sent as the stack starts can come before either (then FAILED, named)."""
        deadline = rospy.get_time() + self.cfg.node.stale_abort_s
        obs = self.observe()
        while ((obs.static_mask is None or obs.robot is None) and rospy.get_time() < deadline
               and not rospy.is_shutdown() and not self.server.is_preempt_requested()):
            rospy.sleep(0.05)
            obs = self.observe()
        return obs

    def _on_idle_timer(self, _event) -> None:
        if not self.active:
            self.publish_cmd(0.0, 0.0)
            with self.nav_lock:  # not while a goal starts
                try:
                    self.navigator.see(self.observe())  # a goal may name someone just unseen
                except Exception as err:  # noqa: BLE001 - the idle timer must never die
                    rospy.logwarn_throttle(5.0, f"{self.name}: idle observation failed: {err}")

    def _show_plan(self, final, path) -> None:
        """Publish the final pose and the global path when they change (an empty path: none)."""
        if path is self._shown[1] and final == self._shown[0]:
            return
        if final is not None and path is None:
            return  # the path comes with the next replanning
        self._shown = (final, path)
        stamp, frame = rospy.Time.now(), self.frames.map
        msg = Path()
        msg.header.stamp, msg.header.frame_id = stamp, frame
        if final is None or path is None:
            self.path_pub.publish(msg)
            return
        for x, y in path.points:
            pose = PoseStamped()
            pose.header = msg.header
            pose.pose.position.x, pose.pose.position.y = float(x), float(y)
            pose.pose.orientation.w = 1.0
            msg.poses.append(pose)
        goal = PoseStamped()
        goal.header = msg.header
        goal.pose.position.x, goal.pose.position.y = final[0], final[1]
        goal.pose.orientation.z = math.sin(final[2] / 2)
        goal.pose.orientation.w = math.cos(final[2] / 2)
        self.goal_pub.publish(goal)
        self.path_pub.publish(msg)

    # -- the action --------------------------------------------------------------------------
    def to_goal(self, msg: NavigateGoal, obs: Observation) -> Goal | Outcome:
        """The message as a core `Goal` with the pose in map, or an `Outcome` if invalid."""
        try:
            target, mode = Target(msg.target_type), Mode(msg.mode)
        except ValueError:
            return Outcome(Status.INVALID_GOAL, f"unknown target_type {msg.target_type} or mode "
                           f"{msg.mode} (target 0..2, mode 0..3)")
        pose = (msg.pose.x, msg.pose.y, msg.pose.theta)
        if not all(math.isfinite(v) for v in (*pose, msg.timeout)):
            return Outcome(Status.INVALID_GOAL,
                           f"non-finite pose ({pose[0]}, {pose[1]}, {pose[2]}) "
                           f"or timeout {msg.timeout}")
        frame = msg.frame_id or self.frames.map
        uses_pose = target == Target.POSE or mode == Mode.GUIDE
        if uses_pose and frame != self.frames.map:
            if frame != self.frames.base:
                return Outcome(Status.INVALID_GOAL, f"unknown frame '{frame}': use "
                               f"'{self.frames.map}' or '{self.frames.base}'")
            if obs.robot is None:
                return Outcome(Status.FAILED, "no robot pose to convert a base_footprint goal")
            rx, ry, ryaw = obs.robot
            c, s = math.cos(ryaw), math.sin(ryaw)
            pose = (rx + c * pose[0] - s * pose[1], ry + s * pose[0] + c * pose[1], ryaw + pose[2])
        return Goal(target, mode, msg.target_id, pose, float(msg.timeout))

    def _result(self, outcome: Outcome, distance: float, t0: float) -> NavigateResult:
        r = NavigateResult()
        r.status, r.message = int(outcome.status), outcome.message
        r.distance = distance if math.isfinite(distance) else -1.0
        r.duration = rospy.get_time() - t0
        return r

    def _finish(self, outcome: Outcome, distance: float, t0: float) -> None:
        result = self._result(outcome, distance, t0)
        end_goal(self.server, self.name, outcome.status.name, result, outcome.message)

    def _execute(self, msg: NavigateGoal) -> None:
        t0 = rospy.get_time()
        self.active = True
        distance = math.nan
        try:
            obs = self._first_observation()
            goal = self.to_goal(msg, obs)
            if isinstance(goal, Outcome):
                return self._finish(goal, distance, t0)
            with self.nav_lock:
                rejected = self.navigator.start(goal, obs)
            if rejected is not None:
                return self._finish(rejected, distance, t0)
            rospy.loginfo(f"{self.name}: goal {goal.mode.name} {goal.target.name} "
                          f"'{goal.target_id}' pose {tuple(round(v, 2) for v in goal.pose)}")
            self.claims.claim(["base"], describe_goal(goal))
            rate = rospy.Rate(self.cfg.node.rate_hz)
            while not rospy.is_shutdown():
                if self.server.is_preempt_requested():
                    self.navigator.cancel()
                    self.publish_cmd(0.0, 0.0)
                    why = ("preempted by a new goal" if self.server.is_new_goal_available()
                           else "cancelled")
                    return self._finish(Outcome(Status.PREEMPTED, why), distance, t0)
                obs = self.observe()
                cmd = self.navigator.step(obs)
                if not self.publish_cmd(cmd.v, cmd.omega):
                    self.navigator.cancel()
                    return self._finish(Outcome(Status.FAILED, f"non-finite command (v={cmd.v}, "
                                                f"omega={cmd.omega}): stopped"), distance, t0)
                self._show_plan(self.navigator.final, self.navigator.path)
                distance = cmd.distance
                if cmd.outcome is not None:
                    return self._finish(cmd.outcome, distance, t0)
                fb = NavigateFeedback()
                fb.distance = distance if math.isfinite(distance) else -1.0
                if obs.robot is not None:
                    fb.robot_pose = Pose2D(*obs.robot)
                self.server.publish_feedback(fb)
                rate.sleep()
            self.navigator.cancel()
            self._finish(Outcome(Status.FAILED, "node shutting down"), distance, t0)
        except Exception as err:  # noqa: BLE001 - a bad goal must never kill the node
            rospy.logerr(f"{self.name}: goal failed: {traceback.format_exc()}")
            self.navigator.cancel()
            self.publish_cmd(0.0, 0.0)
            if self.server.is_active():
                self._finish(Outcome(Status.FAILED, f"internal error: {type(err).__name__}: {err}"),
                             distance, t0)
        finally:
            self.publish_cmd(0.0, 0.0)
            self.claims.release()
            self._show_plan(None, None)
            self.active = False


def serve(make_controller: ControllerFactory = mpc_controller) -> None:
    """Build the node (after ``init_node``) and spin; a bad configuration stops it, named."""
    try:
        SocialMpcNode(make_controller)
    except (ValueError, RuntimeError) as err:
        rospy.logfatal(f"{rospy.get_name().lstrip('/')}: {err}")
        raise SystemExit(1) from err
    rospy.spin()


def main() -> None:
    init_node("social_mpc")
    serve()
