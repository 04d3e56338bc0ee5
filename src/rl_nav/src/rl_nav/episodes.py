"""One controller on one scenario in the fake ARI's `Simulation`, recorded (ROS-free).

Two runners give the same record, `EpisodeRecord`, so that `rl_nav.metrics` treats both alike:

- `run_policy`: a trained policy through `SocialNavEnv` itself (``env.reset``/``env.step``, one
  env step = ``control.period_s``, 0.2 s): the policy sees exactly the env's observations;
- `MpcRunner.run`: the social MPC's `social_mpc_nav.navigator.Navigator` (or the Navigator
  around another local controller: a policy as the RL Navigate server runs it), sim-direct (no ROS),
  on the env's very `Simulation`: the env's ``reset`` sets up the scenario (same world, same
  seed, same people), then the runner calls `Simulation.step` itself at the Navigator's control
  rate (``node.rate_hz``, 10 Hz: 0.1 s). The Navigator's `Observation` is built as the ROS node
  builds it, with the same `social_mpc_nav.maps` functions: the static mask from the world's
  occupancy (what the fake ARI publishes on ``/map``, `grid.occupied_mask`), its ``F_obs``
  (`maps.static_obstacles`), and every ``1 / node.map_rate_hz`` the window, the local grid's
  dynamic obstacles (`maps.dynamic_obstacles` on the simulation's local grid, the
  ``/slam/grid_map`` stand-in) and `maps.mpc_obstacles`. People are the simulation's **true**
  people (all of them, exact velocities: no camera, no field of view, no tracking noise), and its
  groups; the policy's env (by default) also sees true people.

Both end by the env's termination rule: the goal position within ``goal_tolerance_m`` (and the
heading if ``heading_tolerance_rad`` is set) is a success, a refused base step a collision, and
``max_steps * period_s`` of simulated time (60 s) a timeout. The MPC gets the scenario's goal as
a pose goal (GO_TO, no timeout of its own); its own outcome (e.g. UNREACHABLE after its progress
watchdog) ends the run too, recorded as that status in lower case.

Example::

    env = SocialNavEnv(action=policy.action_kind, config=policy.env_config)
    scenario = evaluation_scenarios(1, env.robot_radius_m)[0]
    a = run_policy(policy, scenario, env, seed=0)
    b = MpcRunner(env).run(scenario, seed=0)
    a.outcome, b.outcome, len(a.t_s), len(b.t_s)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import yaml
from ari_fake_robot.simulation import SimObservation, Simulation
from social_mpc_nav.global_path import GlobalPlanner, PlanningError
from social_mpc_nav.grid import Grid, occupied_mask
from social_mpc_nav.local_control import LocalController
from social_mpc_nav.navigator import Goal, Mode, Navigator, Observation, Status, Target
from social_mpc_nav.social import PersonState
from spring_common.people import Posture

from rl_nav.actions import discrete_actions
from rl_nav.env import SocialNavEnv
from rl_nav.scenarios import EVALUATION_CONFIG, EVALUATION_SEEDS, Scenario, generate_scenario
from social_mpc_nav import maps
from social_mpc_nav.config import NavConfig, RobotBounds

Pose = tuple[float, float, float]
SUCCESS, COLLISION, TIMEOUT = "success", "collision", "timeout"
SRC = Path(__file__).resolve().parents[3]  # the workspace's src/ (a source checkout)


@dataclass(frozen=True)
class EpisodeRecord:
    """One episode, sampled at the controller's steps (map frame, SI units).

    Index ``i`` = 0..N is the state after ``i`` control steps (0: at reset): ``t_s`` (N+1,),
    ``poses`` (N+1, 3) the base's (x, y, yaw), ``velocities`` (N+1, 2) the base's executed
    (v m/s, w rad/s), ``people_xy`` (N+1, P, 2) the people's **true** positions (NaN while one is
    absent), ids ``people_ids`` and disc radii ``people_radius_m`` (P,). ``commands`` (N, 2) is
    the command held from ``t_s[i]`` to ``t_s[i + 1]``. ``outcome``: ``success``, ``collision``,
    ``timeout``, or the Navigator's own status (``unreachable``, ``failed``, ...);
    ``collided_with``: ``static`` or the person's id. ``global_path`` (K, 2): the fast-marching
    path from start to goal on the static map (the MPC's global planner), empty if none.
    ``groups``: each group's members as indices into ``people_ids`` (F-formations, for the
    o-space metrics); ``max_linear_mps``: the base's top speed (the time ratio's reference).
    """

    controller: str
    scenario_seed: int | None
    goal: Pose
    outcome: str
    message: str
    collided_with: str | None
    period_s: float
    t_s: np.ndarray
    poses: np.ndarray
    velocities: np.ndarray
    commands: np.ndarray
    people_ids: tuple[str, ...]
    people_xy: np.ndarray
    people_radius_m: np.ndarray
    robot_radius_m: float
    goal_tolerance_m: float
    global_path: np.ndarray
    groups: tuple[tuple[int, ...], ...] = ()
    max_linear_mps: float = math.nan

    @property
    def steps(self) -> int:
        return len(self.commands)

    @property
    def start(self) -> Pose:
        return tuple(float(v) for v in self.poses[0])


class PolicyLike(Protocol):
    """What `run_policy` needs of a policy (`rl_nav.policy.Policy` has it)."""

    action_kind: str

    def act(self, obs: dict[str, np.ndarray]) -> tuple[float, float]:
        """The command (v m/s, w rad/s) for an env observation."""


def evaluation_scenarios(n: int, robot_radius_m: float) -> list[Scenario]:
    """The first ``n`` scenarios of `scenarios.standard_evaluation_set` (seeds 10000...)."""
    if not 1 <= n <= len(EVALUATION_SEEDS):
        raise ValueError(f"episodes={n}: the standard evaluation set has 1 to "
                         f"{len(EVALUATION_SEEDS)} scenarios")
    return [generate_scenario(s, robot_radius_m, EVALUATION_CONFIG) for s in EVALUATION_SEEDS[:n]]


def shipped_nav_config() -> NavConfig:
    """The social MPC's shipped parameters (``social_mpc_nav/config/social_mpc.yaml``)."""
    try:
        import rospkg
        root = Path(rospkg.RosPack().get_path("social_mpc_nav"))
    except Exception:  # no ROS environment: the source tree's copy
        root = SRC / "social_mpc_nav"
    return NavConfig.from_params(yaml.safe_load((root / "config" / "social_mpc.yaml").read_text()))


def static_mask(scenario: Scenario) -> Grid:
    """The world's obstacles as the MPC reads them from ``/map`` (bool, True = occupied)."""
    occ = scenario.world.occupancy()
    return Grid(occupied_mask(occ.data), occ.origin_x, occ.origin_y, occ.resolution_m)


def global_path(mask: Grid, start: Sequence[float], goal: Sequence[float],
                config: NavConfig, robot_radius_m: float) -> np.ndarray:
    """(K, 2) points of the MPC's global path start -> goal; (0, 2) if it finds none."""
    try:
        return GlobalPlanner(config.planner, robot_radius_m).plan(
            mask, tuple(start[:2]), tuple(goal[:2])).points
    except PlanningError:
        return np.zeros((0, 2))


def velocity_to_action(env: SocialNavEnv, v: float, w: float) -> Any:
    """The env action that commands (v, w): the table's index (discrete; the pair must be in the
    table) or the inverse of `actions.continuous_to_velocity` (continuous)."""
    if env.action_kind == "discrete":
        table = discrete_actions()
        error = np.abs(table - np.array([v, w])).sum(axis=1)
        index = int(np.argmin(error))
        if error[index] > 1e-6:
            raise ValueError(f"command ({v}, {w}) is not one of the 28 discrete pairs")
        return index
    v_max, w_max = env.limits.max_linear_mps, env.limits.max_angular_radps
    return np.array([2.0 * (v - env.v_min) / (v_max - env.v_min) - 1.0, w / w_max], np.float32)


class _Recorder:
    """Collects the samples of one episode from the simulation's observations."""

    def __init__(self, sim: Simulation) -> None:
        xy, radii = sim.people.positions_and_radii() if sim.people else (np.zeros((0, 2)), [])
        people = sim.people.ground_truth() if sim.people else []
        self.ids = tuple(p.id for p in people)
        self.radii = np.asarray(radii, float)
        index = {pid: k for k, pid in enumerate(self.ids)}
        self.groups = tuple(tuple(index[m] for m in members if m in index)
                            for members in (sim.people.groups().values() if sim.people else ()))
        self.max_linear_mps = float(sim.limits.max_linear_mps)
        self.t, self.poses, self.vel, self.people, self.commands = [], [], [], [], []

    def add(self, obs: SimObservation, command: Sequence[float] | None = None) -> None:
        if command is not None:
            self.commands.append(tuple(command))
        self.t.append(obs.t_s)
        self.poses.append(obs.pose_map)
        self.vel.append(obs.velocity)
        where = {p.id: (p.x, p.y) for p in obs.people}
        self.people.append([where.get(i, (math.nan, math.nan)) for i in self.ids])

    def record(self, controller: str, scenario: Scenario, outcome: str, message: str,
               collided_with: str | None, period_s: float, robot_radius_m: float,
               goal_tolerance_m: float, path: np.ndarray) -> EpisodeRecord:
        return EpisodeRecord(
            controller=controller, scenario_seed=scenario.seed, goal=tuple(scenario.goal),
            outcome=outcome, message=message, collided_with=collided_with, period_s=period_s,
            t_s=np.array(self.t, float), poses=np.array(self.poses, float).reshape(-1, 3),
            velocities=np.array(self.vel, float).reshape(-1, 2),
            commands=np.array(self.commands, float).reshape(-1, 2), people_ids=self.ids,
            people_xy=np.array(self.people, float).reshape(len(self.t), len(self.ids), 2),
            people_radius_m=self.radii, robot_radius_m=robot_radius_m,
            goal_tolerance_m=goal_tolerance_m, global_path=path, groups=self.groups,
            max_linear_mps=self.max_linear_mps)


def _collided_with(sim: Simulation) -> str | None:
    hit = sim.base.last_collision
    return hit.obstacle if hit is not None else None


def run_policy(policy: PolicyLike, scenario: Scenario, env: SocialNavEnv, seed: int = 0,
               name: str = "policy", nav_config: NavConfig | None = None) -> EpisodeRecord:
    """``policy`` on ``scenario`` through ``env`` (``env.reset(seed=seed, ...)``), recorded.

    ``env`` must have the policy's action kind and env config (``SocialNavEnv(action=
    policy.action_kind, config=policy.env_config)``). ``nav_config``: the planner settings of
    the reference global path (default the MPC's shipped ones).
    """
    if env.action_kind != policy.action_kind:
        raise ValueError(f"the env's actions are {env.action_kind!r}, the policy's "
                         f"{policy.action_kind!r}: build the env with the policy's action kind")
    obs, _ = env.reset(seed=seed, options={"scenario": scenario})
    rec = _Recorder(env.sim)
    rec.add(env.last)
    info: dict[str, Any] = {}
    terminated = truncated = False
    while not (terminated or truncated):
        v, w = policy.act(obs)
        obs, _, terminated, truncated, info = env.step(velocity_to_action(env, v, w))
        rec.add(env.last, info["command"])
    if info["collision"]:
        outcome, hit = COLLISION, _collided_with(env.sim)
        message = f"collision with {hit}"
    elif info["success"]:
        outcome, hit, message = SUCCESS, None, "goal reached"
    else:
        outcome, hit, message = TIMEOUT, None, f"{env.steps} steps without reaching the goal"
    cfg = nav_config or shipped_nav_config()
    path = global_path(static_mask(scenario), scenario.start, scenario.goal, cfg,
                       env.robot_radius_m)
    return rec.record(name, scenario, outcome, message, hit, env.cfg.control.period_s,
                      env.robot_radius_m, env.cfg.termination.goal_tolerance_m, path)


def true_people(obs: SimObservation) -> dict[str, PersonState]:
    """The simulation's people as the Navigator's `PersonState` (true pose and velocity)."""
    return {p.id: PersonState(p.x, p.y, p.yaw, p.vx, p.vy, 0.0, p.posture == Posture.SITTING,
                              p.id) for p in obs.people}


_NAVIGATORS: dict[tuple[NavConfig, RobotBounds], Navigator] = {}


class MpcRunner:
    """The social MPC's Navigator, sim-direct, on ``env``'s simulation (see the module doc).

    One Navigator per configuration serves every episode and every runner of the process: its
    jitted solver compiles at its first solve (5-20 s on a busy 2-core machine), once. With a
    ``controller`` (e.g. `rl_nav.local_controller.RLController`, a policy as the RL Navigate
    server runs it), the runner has a Navigator of its own around that controller. Each episode
    starts with `Navigator.forget` and the clock at 0: nothing of the episode before carries
    over (memory of people, last command, warm start), so an episode run alone, or in another
    order, ends as it did in the campaign.

    Args:
        env: a SocialNavEnv: its `Simulation`, robot, termination rule and time limit are used.
        nav_config: the MPC's parameters; default the shipped ``social_mpc.yaml``.
        name: the record's ``controller``.
        controller: the Navigator's local controller; default its MPC.
    """

    def __init__(self, env: SocialNavEnv, nav_config: NavConfig | None = None,
                 name: str = "mpc", controller: LocalController | None = None) -> None:
        self.env = env
        self.cfg = nav_config or shipped_nav_config()
        self.bounds = RobotBounds.from_robot(env.limits, env.model.base_radius_m)
        key = (self.cfg, self.bounds)
        if controller is not None:
            self.navigator = Navigator(self.cfg, self.bounds, controller)
        else:
            if key not in _NAVIGATORS:
                _NAVIGATORS[key] = Navigator(self.cfg, self.bounds)
            self.navigator = _NAVIGATORS[key]
        self.name = name
        self.margin_m = self.bounds.radius_m + self.cfg.mpc.inflation_m
        self.dt_s = 1.0 / self.cfg.node.rate_hz

    def run(self, scenario: Scenario, seed: int = 0) -> EpisodeRecord:
        """One episode on ``scenario``; the simulation is reset by ``env.reset(seed=seed)``."""
        env, cfg = self.env, self.cfg
        env.reset(seed=seed, options={"scenario": scenario})
        self.navigator.forget()
        sim = env.sim
        mask = static_mask(scenario)
        static_cost = maps.static_obstacles(mask, self.margin_m)
        rec = _Recorder(sim)
        state = env.last
        rec.add(state)
        obstacles = self._obstacles(sim, state, mask, static_cost)
        t_map = state.t_s
        goal = Goal(Target.POSE, Mode.GO_TO, pose=tuple(scenario.goal))
        rejected = self.navigator.start(goal, self._observe(sim, state, mask, obstacles))
        limit_s = env.cfg.termination.max_steps * env.cfg.control.period_s
        outcome, message, hit = None, "", None
        if rejected is not None:
            outcome, message = rejected.status.name.lower(), rejected.message
        while outcome is None:
            cmd = self.navigator.step(self._observe(sim, state, mask, obstacles))
            if cmd.outcome is not None:
                status = cmd.outcome.status
                outcome = SUCCESS if status == Status.SUCCEEDED else status.name.lower()
                message = cmd.outcome.message
                break
            state = sim.step(cmd.v, cmd.omega, self.dt_s, grid=False)
            rec.add(state, (cmd.v, cmd.omega))
            distance = env.distance_to_goal(state.pose_map)
            if state.collisions:
                outcome, hit = COLLISION, state.collisions[0].obstacle
                message = f"collision with {hit}"
            elif env.reached(state.pose_map, distance):
                outcome, message = SUCCESS, "goal reached"
            elif state.t_s >= limit_s - 1e-9:
                outcome = TIMEOUT
                message = f"{limit_s:.0f} s without reaching the goal ({distance:.2f} m left)"
            elif state.t_s - t_map >= 1.0 / cfg.node.map_rate_hz - 1e-9:
                obstacles, t_map = self._obstacles(sim, state, mask, static_cost), state.t_s
        self.navigator.cancel()
        path = global_path(mask, scenario.start, scenario.goal, cfg, env.robot_radius_m)
        return rec.record(self.name, scenario, outcome, message, hit, self.dt_s,
                          env.robot_radius_m, env.cfg.termination.goal_tolerance_m, path)

    def _obstacles(self, sim: Simulation, state: SimObservation, mask: Grid,
                   static_cost: Grid) -> Grid:
        """The node's map update: ``F_obs`` of the static map and of the local grid's dynamic
        obstacles (people removed) in the window around the robot."""
        x, y, _ = state.pose_map
        lg = sim.local_grid_sensor.config
        local = Grid(sim.local_grid(), lg.origin, lg.origin, lg.resolution_m)
        win = maps.map_window(mask, x, y, self.cfg.mpc.window_m)
        dynamic = maps.dynamic_obstacles(local, state.pose_map, win,
                                         true_people(state).values())
        return maps.mpc_obstacles(static_cost, win, dynamic, self.margin_m)

    def _observe(self, sim: Simulation, state: SimObservation, mask: Grid,
                 obstacles: Grid) -> Observation:
        groups = {g: tuple(m) for g, m in sim.people.groups().items()} if sim.people else {}
        return Observation(state.t_s, tuple(state.pose_map),
                           true_people(state), groups, mask, obstacles)
