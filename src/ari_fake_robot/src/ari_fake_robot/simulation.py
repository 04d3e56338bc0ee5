"""The fake ARI's whole simulation, robot and people coupled, without ROS (numpy).

`Simulation` owns what the fake ARI node simulates, so that the node and a reinforcement-learning
environment step exactly the same model:

- the base (`BaseSim`: limits, acceleration ramps, command timeout, collision refusal against
  the world's walls/furniture and the people's discs, odometry),
- the joint groups (`JointGroupSim`, one per controller) and the eyes (`Eyes`),
- the people (`PeopleSimulation`: social force, reacting to the robot's disc),
- the head camera's perception (`Perception`), its pose from the base pose and the head joints
  through the robot description,
- the robot-centric local occupancy grid (`LocalGridSensor`),
- the ground truth of robot-person distances (`ClosestApproach`, centre to centre, every base
  tick and people sync, whether the camera sees the person or not) and the social labels (who
  faces, approaches, waves, speaks to whom; `ground_truth()`),
- the head camera's image (`HeadCamera`, rendered on demand by `camera_frame()` at the optical
  frame of the URDF; its own generator, so rendering or not never changes the trajectories).

One random generator, seeded by `reset`, serves the base's odometry noise and the perception's
noise and dropouts (as in the node): the same seed and world give the same trajectories.

Two ways to drive it:

- `step(v, w, dt_s)` (RL): a velocity command, then the base, joints, eyes, people, perception
  and local grid advanced by ``dt_s`` on the simulation's own clock (t = 0 at `reset`); returns a
  `SimObservation` of plain Python/numpy values;
- the node's timers call the parts at their own rates and times (any epoch):
  `advance_robot(t)`, `step_eyes(dt, target)`, `step_people(...)`, `sync_people()`,
  `local_grid()`.

Example::

    sim = Simulation(SimulationConfig(), model, limits, Frames(), world, seed=0)
    for _ in range(100):
        obs = sim.step(0.5, 0.1, 0.1)
    obs.pose_map, obs.perceived, obs.local_grid.shape, obs.collisions
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from spring_common.robot_model import (
    DEFAULT_CONTROLLERS,
    BaseLimits,
    Frames,
    RobotModel,
    TrajectoryController,
)
from spring_common.world import World

from ari_fake_robot.base import BaseSim, BaseSimConfig, Collision, Pose, StaticClearance
from ari_fake_robot.camera import CameraFrame, CameraParams, HeadCamera
from ari_fake_robot.config import FakeAriConfig
from ari_fake_robot.eyes import Eyes, EyesConfig
from ari_fake_robot.ground_truth import ClosestApproach, GroundTruth, TruePerson, social_labels
from ari_fake_robot.joints import GoalReport, JointGroupSim
from ari_fake_robot.local_grid import LocalGridConfig, LocalGridSensor
from ari_fake_robot.people_params import (
    LabelParams,
    PeopleConfig,
    PeopleSimParams,
    PerceptionParams,
    PublisherParams,
)
from ari_fake_robot.people_sim import PeopleSimulation, PersonState
from ari_fake_robot.perception import Observation, Perception

WHEEL_JOINTS = ("wheel_left_joint", "wheel_right_joint")


@dataclass(frozen=True)
class SimulationConfig:
    """The simulation's settings (defaults = the fake ARI's); robot constants are not here.

    ``people=False`` simulates no people at all (the node without its people part).
    """

    rate_hz: float = 50.0
    odom_noise_linear: float = 0.0
    odom_noise_angular: float = 0.0
    # trajectory controller -> the prefix of its joints (/robot/controllers, controllers.yaml)
    controllers: Mapping[str, str] = field(
        default_factory=lambda: {n: c.joints for n, c in DEFAULT_CONTROLLERS.items()})
    initial_joints: Mapping[str, float] = field(default_factory=dict)
    local_grid: LocalGridConfig = field(default_factory=LocalGridConfig)
    eyes: EyesConfig = field(default_factory=EyesConfig)
    people_sim: PeopleSimParams = field(default_factory=PeopleSimParams)
    perception: PerceptionParams = field(default_factory=PerceptionParams)
    people: bool = True
    camera: CameraParams = field(default_factory=CameraParams)
    publisher: PublisherParams = field(default_factory=PublisherParams)  # body, face heights
    labels: LabelParams = field(default_factory=LabelParams)

    @classmethod
    def from_fake_ari(cls, config: FakeAriConfig, people: PeopleConfig | None = None,
                      with_people: bool = True,
                      controllers: Mapping[str, TrajectoryController] | None = None
                      ) -> SimulationConfig:
        """The settings of the fake ARI node (``~`` and ``~people`` parameters, the robot's
        ``/robot/controllers``; their defaults where None)."""
        people = people if people is not None else PeopleConfig()
        controllers = DEFAULT_CONTROLLERS if controllers is None else controllers
        return cls(rate_hz=config.rate_hz, odom_noise_linear=config.odom_noise_linear,
                   odom_noise_angular=config.odom_noise_angular,
                   controllers={name: c.joints for name, c in controllers.items()},
                   initial_joints=dict(config.initial_joints), local_grid=config.local_grid,
                   eyes=config.eyes, people_sim=people.sim, perception=people.perception,
                   people=with_people, camera=config.camera, publisher=people.publisher,
                   labels=people.labels)


@dataclass(frozen=True)
class SimObservation:
    """What one `Simulation.step` gives back (map frame unless named; SI units).

    ``pose_map``/``pose_odom``: (x, y, yaw) of the base in map and in odom; ``velocity``:
    (v m/s, w rad/s) executed; ``camera_pose``: (x, y, yaw) of the head camera in map;
    ``people``: ground truth of the present people; ``perceived``: the head camera's tracks
    (as published per ROS4HRI); ``local_grid``: (H, W) int8, base frame (None if not asked);
    ``collisions``: the refused base steps of this step.
    """

    t_s: float
    pose_map: Pose
    pose_odom: Pose
    velocity: tuple[float, float]
    joints: dict[str, float]
    camera_pose: Pose
    people: list[PersonState]
    perceived: list[Observation]
    local_grid: np.ndarray | None
    collisions: list[Collision]


class Simulation:
    """The fake ARI's robot and people, coupled; see the module docstring.

    Args:
        config: SimulationConfig (the node builds it from its parameters).
        model: the robot description (joints, limits, wheel and base geometry, link chain).
        limits: the base's velocity/acceleration limits (``/mobile_base_controller``).
        frames: TF frame names (``base``, ``camera``, ``eyes`` are used here).
        world: the initial world; `reset` may change it.
        seed: seed of the random generator.
        t0_s: the clock at the start (the node passes ROS time; RL leaves 0).
    """

    def __init__(self, config: SimulationConfig, model: RobotModel, limits: BaseLimits,
                 frames: Frames, world: World, seed: int = 0, t0_s: float = 0.0) -> None:
        self.config = config
        self.model = model
        self.limits = limits
        self.frames = frames
        self.base_config = BaseSimConfig.from_model(
            model, limits, rate_hz=config.rate_hz, odom_noise_linear=config.odom_noise_linear,
            odom_noise_angular=config.odom_noise_angular)
        self._joint_names: dict[str, list[str]] = {}
        for controller, prefix in config.controllers.items():
            names = model.joints_of_group(prefix)
            if not names:
                raise ValueError(f"controllers.{controller}: no movable joint of the robot "
                                 f"description starts with '{prefix}'")
            self._joint_names[controller] = names
        for name in WHEEL_JOINTS:
            model.joint(name)
        self.wheel_names = list(WHEEL_JOINTS)
        self.world: World | None = None
        self._camera: HeadCamera | None = None  # built at the first camera_frame()
        self._chains: dict[str, tuple[list[str], tuple[float, ...], np.ndarray]] = {}  # per link
        self.reset(seed, world, t0_s)

    # -- episodes ----------------------------------------------------------------------------
    def reset(self, seed: int, world: World | None = None, t0_s: float = 0.0) -> None:
        """Everything back to the world's start, one generator reseeded with ``seed``.

        A new ``world`` rebuilds its distance fields and sensors; the same world reuses them.
        """
        if world is not None and world is not self.world:
            self._load_world(world)
        if self.world is None:
            raise ValueError("reset: no world given and none loaded before")
        self.rng = np.random.default_rng(seed)
        self.seed = seed
        if self._camera is not None:
            self._camera.reseed(seed)
        self.t_s = float(t0_s)
        self._last_tick_s = self.t_s
        self.base = BaseSim(self.base_config, pose=self.world.robot_pose,
                            clearance=self._clearance, rng=self.rng, t0_s=self.t_s)
        self.groups = {c: JointGroupSim(self.model, names, self.config.initial_joints)
                       for c, names in self._joint_names.items()}
        self.eyes = Eyes(self.config.eyes)
        self.people: PeopleSimulation | None = None
        self.perception: Perception | None = None
        if self.config.people:
            if self._people_template is None:
                self._people_template = PeopleSimulation(self.world, self.config.people_sim,
                                                         self.rng)
            self.people = self._people_template
            self.people.rng = self.rng
            self.people.reset()
            self.perception = Perception(self.config.perception, self.rng, self.world.occupancy())
        self.perceived: list[Observation] = []
        self.closest = ClosestApproach()
        self._synced: tuple[list[PersonState], np.ndarray, np.ndarray] = (
            [], np.zeros((0, 2)), np.zeros(0))  # the people as the base last learnt them

    def _load_world(self, world: World) -> None:
        self.world = world
        grid = world.occupancy()
        self._clearance = StaticClearance(grid)
        self.local_grid_sensor = LocalGridSensor(self.config.local_grid, grid)
        self._people_template: PeopleSimulation | None = None  # built at reset, kept per world

    # -- geometry ----------------------------------------------------------------------------
    def joint_positions(self) -> dict[str, float]:
        """Positions (rad) of every simulated joint but the wheels."""
        out: dict[str, float] = {}
        for group in self.groups.values():
            out.update(group.state())
        return out

    def link_in_map(self, link: str) -> np.ndarray:
        """4x4 pose of a robot link in map, from the base pose and the joint state."""
        return pose_matrix(*self.base.pose) @ self._link_in_base(link)

    def _link_in_base(self, link: str) -> np.ndarray:
        """``model.transform(base, link, joint positions)``, the product of its chain redone
        only when a joint of the chain has moved (the head mostly rests): the same matrix."""
        positions = self.joint_positions()
        names, key, transform = self._chains.get(link) or (
            [j.name for j in self.model.chain(self.frames.base, link)], None, None)
        now = tuple(positions.get(name, 0.0) for name in names)
        if now != key:
            transform = self.model.transform(self.frames.base, link, positions)
            self._chains[link] = (names, now, transform)
        return transform

    def camera_optical_in_map(self) -> np.ndarray:
        """4x4 pose in map of the head camera's optical frame (z forward, x right, y down)."""
        return self.link_in_map(self.frames.camera_optical)

    def camera_pose(self) -> Pose:
        """(x, y, yaw) of the head camera in map: where the head joints point it."""
        camera = self.link_in_map(self.frames.camera)
        return (float(camera[0, 3]), float(camera[1, 3]),
                math.atan2(camera[1, 0], camera[0, 0]))

    # -- the parts, at the caller's times (the node's timers) ----------------------------------
    def command_joints(self, controller: str, joint_names: Sequence[str],
                       points: Sequence[tuple[float, Sequence[float]]],
                       t_s: float | None = None, start_s: float | None = None) -> GoalReport:
        """A trajectory goal for one controller (see `JointGroupSim.set_goal`), now if no t_s."""
        now = self.t_s if t_s is None else t_s
        return self.groups[controller].set_goal(now, list(joint_names), points, start_s=start_s)

    def advance_robot(self, t_s: float) -> tuple[list[Collision], float]:
        """Base up to ``t_s`` (fixed substeps), then the joints; returns (collisions, dt_s).

        ``dt_s`` is the time since the previous call (0 if the clock went back); the eyes are
        stepped separately (`step_eyes`), after the joints, as their target needs the new pose.
        """
        dt = max(t_s - self._last_tick_s, 0.0)
        self._last_tick_s = t_s
        self.t_s = t_s
        collisions = self.base.advance_to(t_s)
        for group in self.groups.values():
            group.step(t_s, dt)
        self._track_closest()
        return collisions, dt

    def step_eyes(self, dt_s: float, target_map: Sequence[float] | None) -> None:
        """The eyes towards a point in map (m) for ``dt_s``; None: back to rest."""
        target = None
        if target_map is not None:
            eyes = self.link_in_map(self.frames.eyes)
            target = (np.linalg.inv(eyes) @ np.append(np.asarray(target_map, float), 1.0))[:3]
        self.eyes.step(dt_s, target)

    def step_people(self, t_world_s: float, dt_s: float, t_perception_s: float,
                    robot_xy: Sequence[float] | None = None,
                    camera_pose: Sequence[float] | None = None) -> list[Observation]:
        """People by ``dt_s`` (timeline at ``t_world_s``), then what the camera perceives.

        ``robot_xy`` and ``camera_pose`` default to the current ones (the node passes a
        snapshot taken under its lock). The base learns the new discs only at `sync_people`.
        """
        if self.people is None or self.perception is None:
            return []
        self._step_people(t_world_s, dt_s, t_perception_s, robot_xy, camera_pose)
        return self.perceived

    def _step_people(self, t_world_s: float, dt_s: float, t_perception_s: float,
                     robot_xy: Sequence[float] | None, camera_pose: Sequence[float] | None
                     ) -> list[PersonState]:
        """`step_people` (people and perception present); returns the people's new truth."""
        robot = self.base.pose[:2] if robot_xy is None else robot_xy
        camera = self.camera_pose() if camera_pose is None else camera_pose
        self.people.step(t_world_s, dt_s, robot, self.base_config.radius_m)
        states = self.people.ground_truth()
        self.perceived = self.perception.observe(t_perception_s, camera, states)
        return states

    def sync_people(self) -> None:
        """The people's current discs become the base's obstacles (and the local grid's)."""
        if self.people is None:
            return
        self._sync_people(self.people.ground_truth())

    def _sync_people(self, states: list[PersonState]) -> None:
        """`sync_people` with the people's ground truth as it is now (``states``)."""
        xy, radii = self.people.positions_and_radii()
        self.base.set_people(xy, radii, [p.id for p in states])
        self._synced = (states, xy, radii)
        self._track_closest()

    def _track_closest(self) -> np.ndarray:
        """One ground-truth distance sample: the base now, the people as last synced."""
        states, xy, radii = self._synced
        return self.closest.update(self.t_s, self.base.pose[:2], [p.id for p in states], xy,
                                   self._detected(), radii)

    def _detected(self) -> set[str]:
        """Who the camera detected at the last people step (a coasting track is not)."""
        return {o.person_id for o in self.perceived if o.measured}

    def ground_truth(self) -> GroundTruth:
        """Robot, present people (as last synced) and closest approaches, from the simulation.

        Unlike ``perceived``, everyone present is here, in the camera's view or not.
        """
        states, xy, radii = self._synced
        detected = self._detected()
        d = self._track_closest()
        people = [TruePerson(s, float(r), float(dist), s.id in detected)
                  for s, r, dist in zip(states, radii, d, strict=True)]
        return GroundTruth(self.t_s, self.base.pose, self.base_config.radius_m, people,
                           self.closest.per_person(),
                           social_labels(states, self.base.pose[:2], self.config.labels))

    @property
    def synced_people(self) -> list[PersonState]:
        """The people as of the last `sync_people` (a consistent snapshot for other threads)."""
        return self._synced[0]

    def camera_frame(self, camera_in_map: np.ndarray | None = None,
                     people: Sequence[PersonState] | None = None) -> CameraFrame:
        """The head camera's image and per-person 2-D truth (see `ari_fake_robot.camera`).

        Defaults: the optical frame's pose now, the people as last synced; walls and furniture
        hide people as they do for `Perception` (its line of sight from the camera).
        """
        if self._camera is None:
            self._camera = HeadCamera(self.config.camera, self.config.publisher, self.seed)
        cam = self.camera_optical_in_map() if camera_in_map is None else camera_in_map
        states = self.synced_people if people is None else people
        perception = self.perception
        origin = cam[:2, 3].copy()

        def line_of_sight(xy: np.ndarray) -> np.ndarray:
            return perception.line_of_sight(origin, xy)
        seeing = perception is not None and perception.occupancy is not None
        return self._camera.render(self.t_s, cam, states, line_of_sight if seeing else None)

    def local_grid(self) -> np.ndarray:
        """The local occupancy grid at the base's pose with the discs the base knows."""
        xy, radii = self.base.people_discs
        return self.local_grid_sensor.compute(self.base.pose, xy, radii)

    # -- one environment step ----------------------------------------------------------------
    def step(self, v_mps: float, w_radps: float, dt_s: float,
             look_at_map: Sequence[float] | None = None, grid: bool = True) -> SimObservation:
        """Commands (v, w) now, then advances everything by ``dt_s`` seconds.

        Order: base (fixed substeps of 1/rate_hz, so ``dt_s`` should be a multiple), joints,
        eyes, people (reacting to the robot's new pose), perception from the new camera pose,
        the people's discs to the base, the local grid. Raises ValueError on a non-finite
        command or a ``dt_s`` that is not finite and > 0.
        """
        if not (math.isfinite(dt_s) and dt_s > 0.0):
            raise ValueError(f"step: dt_s={dt_s!r} must be a finite number > 0")
        self.base.command(self.t_s, v_mps, w_radps)
        collisions, dt = self.advance_robot(self.t_s + dt_s)
        self.step_eyes(dt, look_at_map)
        camera = self.camera_pose()
        states = []  # the people's truth, read once for perception, the base and the result
        if self.people is not None and self.perception is not None:
            states = self._step_people(self.t_s, dt, self.t_s, None, camera)
            self._sync_people(states)
        return self._observation(collisions, grid, camera, list(states))

    def observe(self, collisions: Sequence[Collision] = (), grid: bool = True,
                camera_pose: Pose | None = None) -> SimObservation:
        """The current state as plain values (see `SimObservation`)."""
        people = self.people.ground_truth() if self.people is not None else []
        return self._observation(collisions, grid, camera_pose, people)

    def _observation(self, collisions: Sequence[Collision], grid: bool,
                     camera_pose: Pose | None, people: list[PersonState]) -> SimObservation:
        return SimObservation(
            t_s=self.t_s, pose_map=self.base.pose, pose_odom=self.base.odom_pose,
            velocity=self.base.velocity, joints=self.joint_positions(),
            camera_pose=self.camera_pose() if camera_pose is None else camera_pose,
            people=people, perceived=list(self.perceived),
            local_grid=self.local_grid() if grid else None, collisions=list(collisions))


def pose_matrix(x: float, y: float, yaw: float) -> np.ndarray:
    """4x4 homogeneous matrix of a planar pose."""
    c, s = math.cos(yaw), math.sin(yaw)
    out = np.eye(4)
    out[:2, :2] = [[c, -s], [s, c]]
    out[0, 3], out[1, 3] = x, y
    return out
