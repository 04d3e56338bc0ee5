"""`SocialNavEnv`: gymnasium navigation among people over the fake ARI's simulation (ROS-free).

The env steps `ari_fake_robot.simulation.Simulation`, the very model the fake ARI node runs, with
the robot description and base limits of the shipped ``ari.urdf`` and ``base.yaml``; episodes
are scenarios of `rl_nav.scenarios` (or given ones). Settings: ``config/env.yaml``
(`rl_nav.env_config`).

Actions: ``"discrete"``: ``Discrete(28)``, the seed's (v, w) pairs (`actions.py`);
``"continuous"``: ``Box(-1, 1, (2,))`` mapped onto v in [0 or min_linear, max_linear],
w in [-max_angular, max_angular] of the base limits. A command holds for ``control.period_s``.

Observation ``Dict``:

- ``"grid"`` float32 (C, H, W), the local grid's layout (x forward = columns, y left = rows,
  centred on the base): 0 = the simulated range sensor's occupancy (walls, furniture and people
  as it sees them: 0.05 free, 0.95 occupied, 0.5 unknown), 1 = people's discs (1 inside), 2-3 =
  their (vx, vy) in the robot frame / max_person_speed on their discs (optional);
- ``"goal"`` float32 (distance_m, angle_rad) of the goal position in the robot frame.

Reward per step (weights from ``reward``; d = edge-to-edge distance to the nearest person):

    progress   +w (d_goal_before - d_goal_after)
    success    +bonus when the goal is reached (terminates)
    collision  -penalty when the base hit a wall, furniture or person (terminates)
    intimate   -w clip((r_i - d) / r_i, 0, 1)
    personal   -w clip((r_p - max(d, r_i)) / (r_p - r_i), 0, 1)
    time       -w
    smoothness -w (|dv| / v_range + |dw| / w_range), the change of command

Example::

    env = gymnasium.make("SpringSocialNav-v0", action="discrete")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    info["reward_terms"], info["min_person_distance_m"], info["success"]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml
from ari_fake_robot.local_grid import LocalGridConfig
from ari_fake_robot.simulation import SimObservation, Simulation, SimulationConfig
from gymnasium import spaces
from social_mpc_nav.global_path import GlobalPlanner, PlanningError
from social_mpc_nav.grid import Grid
from spring_common.people import wrap_angle
from spring_common.robot_model import BaseLimits, Frames, RobotModel

from rl_nav.actions import N_DISCRETE_ACTIONS, to_velocity
from rl_nav.env_config import EnvConfig, load_env_config
from rl_nav.observation import ObservationBuilder
from rl_nav.scenarios import Scenario, ScenarioConfig, generate_scenario
from social_mpc_nav.config import PlannerParams

BRINGUP = Path(__file__).resolve().parents[3] / "spring_bringup"


def shipped_robot() -> tuple[RobotModel, BaseLimits]:
    """ARI's description and base limits as shipped (``spring_bringup``)."""
    try:
        import rospkg
        root = Path(rospkg.RosPack().get_path("spring_bringup"))
    except Exception:  # no ROS environment: the source tree's copy
        root = BRINGUP
    model = RobotModel.from_urdf((root / "urdf" / "ari.urdf").read_text())
    limits = BaseLimits.from_params(yaml.safe_load((root / "config/robot/base.yaml").read_text()))
    return model, limits


class SocialNavEnv(gym.Env):
    """See the module docstring.

    Args:
        action: "discrete" or "continuous".
        config: an EnvConfig, a path to an env.yaml, or None (the package's env.yaml).
        scenario_config: the generator's settings for scenarios drawn at reset.
        scenarios: a fixed list to draw from instead (e.g. `standard_evaluation_set`).
        robot: (RobotModel, BaseLimits); default the shipped ones.
    """

    metadata = {"render_modes": []}

    def __init__(self, action: str = "discrete", config: EnvConfig | str | Path | None = None,
                 scenario_config: ScenarioConfig | None = None,
                 scenarios: Sequence[Scenario] | None = None,
                 robot: tuple[RobotModel, BaseLimits] | None = None) -> None:
        if action not in ("discrete", "continuous"):
            raise ValueError(f"action={action!r}: 'discrete' or 'continuous'")
        self.cfg = config if isinstance(config, EnvConfig) else load_env_config(config)
        self.model, self.limits = robot if robot is not None else shipped_robot()
        self.action_kind = action
        self.scenario_config = scenario_config
        self.scenarios = list(scenarios) if scenarios is not None else None
        o = self.cfg.observation
        self.sim_config = SimulationConfig(local_grid=LocalGridConfig(
            size_m=o.size_m, resolution_m=o.resolution_m, range_m=o.range_m))
        self.cfg.check_rate(self.sim_config.rate_hz)
        self.robot_radius_m = self.model.base_radius_m
        self.person_radius_m = self.sim_config.people_sim.person_radius_m
        self.v_min = self.limits.min_linear_mps if self.cfg.control.allow_reverse else 0.0
        if action == "discrete":
            self.action_space: spaces.Space = spaces.Discrete(N_DISCRETE_ACTIONS)
        else:
            self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        n = self.sim_config.local_grid.cells
        self.observation_space = spaces.Dict({
            "grid": spaces.Box(-1.0, 1.0, (self.cfg.n_channels, n, n), np.float32),
            "goal": spaces.Box(np.array([0.0, -math.pi], np.float32),
                               np.array([o.max_goal_distance_m, math.pi], np.float32)),
        })
        # what the base can cover in one step: the progress term's bound (a replanned path or a
        # skipped waypoint changes the route distance without any motion)
        self.max_step_m = 1.5 * self.limits.max_linear_mps * self.cfg.control.period_s
        self.builder = ObservationBuilder(o, self.person_radius_m)
        self.range_sensor = o.obstacles == "range_sensor"
        self.planner = GlobalPlanner(PlannerParams(), self.robot_radius_m)
        self.sim: Simulation | None = None
        self.scenario: Scenario | None = None

    # -- episodes ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """``options["scenario"]``: run that Scenario; else one drawn from ``np_random``."""
        super().reset(seed=seed)
        options = options or {}
        if "scenario" in options:
            scenario = options["scenario"]
        elif self.scenarios is not None:
            scenario = self.scenarios[int(self.np_random.integers(len(self.scenarios)))]
        else:
            scenario = generate_scenario(self.np_random, self.robot_radius_m,
                                         self.scenario_config)
        sim_seed = int(self.np_random.integers(2**31))
        if self.sim is None:
            self.sim = Simulation(self.sim_config, self.model, self.limits, Frames(),
                                  scenario.world, seed=sim_seed)
        else:
            self.sim.reset(sim_seed, scenario.world)
        self.sim.sync_people()  # the people's discs are obstacles from the first step
        self.scenario = scenario
        self.steps = 0
        self.command = (0.0, 0.0)
        self.collisions = 0
        occupancy = scenario.world.occupancy()
        self.static_mask = Grid(occupancy.data >= 50, occupancy.origin_x, occupancy.origin_y,
                                occupancy.resolution_m)
        self.last = self.sim.observe(grid=self.range_sensor)
        self.plan(self.last.pose_map)
        self.goal_distance = self.route_distance(self.last.pose_map)
        return self.observation(self.last), self.metrics(self.last, {}, False, False)

    def step(self, action: Any) -> tuple[dict[str, np.ndarray], float, bool, bool, dict]:
        if self.sim is None:
            raise RuntimeError("step before reset")
        v, w = self.to_velocity(action)
        c = self.cfg.control
        collisions = []
        for k in range(c.substeps):
            obs = self.sim.step(v, w, c.period_s / c.substeps,
                                grid=self.range_sensor and k == c.substeps - 1)
            collisions += obs.collisions
        self.steps += 1
        self.collisions += len(collisions)
        collided = bool(collisions)
        distance = self.route_distance(obs.pose_map)
        success = not collided and self.reached(obs.pose_map, self.distance_to_goal(obs.pose_map))
        terms = self.reward_terms(obs, distance, (v, w), collided, success)
        self.goal_distance, self.command, self.last = distance, (v, w), obs
        terminated = collided or success
        truncated = not terminated and self.steps >= self.cfg.termination.max_steps
        info = self.metrics(obs, terms, collided, success)
        return self.observation(obs), float(sum(terms.values())), terminated, truncated, info

    def to_velocity(self, action: Any) -> tuple[float, float]:
        return to_velocity(action, self.action_kind, self.limits, self.cfg.control.allow_reverse)

    # -- goal, reward ------------------------------------------------------------------------
    def distance_to_goal(self, pose: Sequence[float]) -> float:
        gx, gy, _ = self.scenario.goal
        return math.hypot(gx - pose[0], gy - pose[1])

    def plan(self, pose: Sequence[float]) -> None:
        """The global path from ``pose`` (the MPC's planner, replanned at its period); without
        one (the planner found none), the final goal serves as the only waypoint."""
        goal_xy = tuple(self.scenario.goal[:2])
        try:
            self.waypoints = self.planner.plan(self.static_mask, tuple(pose[:2]),
                                               goal_xy).waypoints
        except PlanningError:
            self.waypoints = np.array([goal_xy], float)
        self.wp_index = 0
        self.t_plan = self.steps * self.cfg.control.period_s

    def waypoint(self, pose: Sequence[float]) -> tuple[float, float]:
        """The waypoint the MPC would steer to from ``pose`` (`GlobalPlanner.next_waypoint`).
        The world's walls do not move, so the path is replanned only when the robot has lost
        sight of its waypoint (at most once per ``replan_period_s``), not periodically."""
        xy = tuple(pose[:2])
        self.wp_index = self.planner.next_waypoint(self.static_mask, self.waypoints,
                                                   self.wp_index, xy)
        t_s = self.steps * self.cfg.control.period_s
        if (t_s - self.t_plan >= self.planner.params.replan_period_s and not
                self.planner.visible(self.static_mask, xy, tuple(self.waypoints[self.wp_index]))):
            self.plan(pose)
            self.wp_index = self.planner.next_waypoint(self.static_mask, self.waypoints, 0, xy)
        return tuple(self.waypoints[self.wp_index])

    def route_distance(self, pose: Sequence[float]) -> float:
        """Distance to the goal along the path: to the current waypoint, then waypoint to
        waypoint (the progress reward; straight-line progress would pull into walls)."""
        wx, wy = self.waypoint(pose)
        rest = self.waypoints[self.wp_index:]
        return (math.hypot(wx - pose[0], wy - pose[1])
                + float(np.linalg.norm(np.diff(rest, axis=0), axis=1).sum()))

    def reached(self, pose: Sequence[float], distance: float) -> bool:
        t = self.cfg.termination
        if distance > t.goal_tolerance_m:
            return False
        return (t.heading_tolerance_rad is None
                or abs(wrap_angle(self.scenario.goal[2] - pose[2])) <= t.heading_tolerance_rad)

    def min_person_distance(self, obs: SimObservation) -> float:
        """Edge-to-edge distance (m) of the robot's disc to the nearest person's (inf: nobody)."""
        x, y, _ = obs.pose_map
        d = [math.hypot(p.x - x, p.y - y) for p in obs.people]
        return (min(d) - self.robot_radius_m - self.person_radius_m) if d else math.inf

    def reward_terms(self, obs: SimObservation, distance: float, command: tuple[float, float],
                     collided: bool, success: bool) -> dict[str, float]:
        r = self.cfg.reward
        d = self.min_person_distance(obs)
        intimate = min(max((r.intimate_radius_m - d) / r.intimate_radius_m, 0.0), 1.0)
        personal = min(max((r.personal_radius_m - max(d, r.intimate_radius_m))
                           / (r.personal_radius_m - r.intimate_radius_m), 0.0), 1.0)
        v_range = self.limits.max_linear_mps - self.v_min
        w_range = 2 * self.limits.max_angular_radps
        change = (abs(command[0] - self.command[0]) / v_range
                  + abs(command[1] - self.command[1]) / w_range)
        return {
            "progress": r.progress * float(np.clip(self.goal_distance - distance,
                                                   -self.max_step_m, self.max_step_m)),
            "success": r.success_bonus if success else 0.0,
            "collision": -r.collision_penalty if collided else 0.0,
            "intimate": -r.intimate_penalty * intimate,
            "personal": -r.personal_penalty * personal,
            "time": -r.time_penalty,
            "smoothness": -r.smoothness_penalty * change,
        }

    def metrics(self, obs: SimObservation, terms: dict[str, float], collided: bool,
                success: bool) -> dict[str, Any]:
        return {"reward_terms": terms, "distance_to_goal_m": self.goal_distance,
                "min_person_distance_m": self.min_person_distance(obs), "collision": collided,
                "collisions": self.collisions, "success": success, "is_success": success,
                "steps": self.steps,
                "command": self.command, "goal_kind": self.scenario.goal_kind}

    # -- observation -------------------------------------------------------------------------
    def observation(self, obs: SimObservation) -> dict[str, np.ndarray]:
        o = self.cfg.observation
        if o.people_source == "true":
            people = [(p.x, p.y, p.vx, p.vy) for p in obs.people]
        else:
            people = [(p.x, p.y, 0.0, 0.0) for p in obs.perceived]
        sensed = None
        if self.range_sensor:
            local = obs.local_grid.astype(np.float32)
            sensed = np.where(local < 0, 0.5, local / 100.0)
        target = (self.waypoints[self.wp_index] if o.goal == "waypoint"
                  else self.scenario.goal[:2])
        return self.builder.build(obs.pose_map, self.static_mask, people, target, sensed)
