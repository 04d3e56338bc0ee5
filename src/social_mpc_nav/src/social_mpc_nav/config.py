"""Configuration of the social navigation, read once from ROS params into frozen dataclasses.

Every field has the default documented in ``config/social_mpc.yaml``. Robot constants (velocity
and acceleration limits, base radius) are not here: they come from the robot description and
``spring_bringup/config/robot/base.yaml`` through `RobotBounds.from_robot`.

Example:
    >>> cfg = NavConfig.from_params({"mpc": {"horizon_steps": 15}})
    >>> cfg.mpc.horizon_steps, cfg.mpc.dt_s
    (15, 0.2)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields

from social_mpc_nav.social import SocialParams


@dataclass(frozen=True)
class RobotBounds:
    """The base's limits as the MPC needs them (m/s, rad/s, m/s^2, rad/s^2, m)."""

    v_min: float
    v_max: float
    omega_max: float
    accel_lin: float
    accel_ang: float
    radius_m: float

    @classmethod
    def from_robot(cls, limits, base_radius_m: float) -> RobotBounds:
        """From ``spring_common.robot_model.BaseLimits`` and ``RobotModel.base_radius_m``."""
        return cls(limits.min_linear_mps, limits.max_linear_mps, limits.max_angular_radps,
                   limits.max_linear_accel_mps2, limits.max_angular_accel_radps2,
                   float(base_radius_m))

    def clamp(self, v: float, w: float) -> tuple[float, float]:
        return (min(max(v, self.v_min), self.v_max), min(max(w, -self.omega_max), self.omega_max))


@dataclass(frozen=True)
class MpcParams:
    """Receding-horizon objective and solvers (see config/social_mpc.yaml for the meaning)."""

    horizon_steps: int = 20
    dt_s: float = 0.2
    w_goal: float = 1.0
    w_terminal: float = 4.0
    w_heading: float = 1.0
    lambda_obs: float = 40.0
    lambda_soc: float = 6.0
    lambda_u: float = 0.05
    lambda_du: float = 0.2
    inflation_m: float = 0.1
    safety_margin_m: float = 0.05
    solver: str = "fast"
    fast_iterations: int = 25
    fast_learning_rate: float = 0.15
    fast_starts: int = 4
    reference_max_iter: int = 100
    reference_social: str = "grid"
    max_people: int = 16
    max_groups: int = 8
    window_m: float = 12.0
    window_recentre_m: float = 1.5
    social_grid_m: float = 10.0

    def __post_init__(self) -> None:
        if self.solver not in ("fast", "reference"):
            raise ValueError(f"mpc.solver: {self.solver!r} is not one of fast, reference")
        if self.reference_social not in ("grid", "predicted"):
            raise ValueError(f"mpc.reference_social: {self.reference_social!r} is not one of "
                             "grid, predicted")
        if not 1 <= self.fast_starts <= 5:
            raise ValueError(f"mpc.fast_starts: {self.fast_starts!r} must be in 1..5")
        for name in ("horizon_steps", "fast_iterations", "reference_max_iter", "max_people",
                     "max_groups"):
            if getattr(self, name) < 1:
                raise ValueError(f"mpc.{name}: {getattr(self, name)!r} must be an integer >= 1")
        _positive(self, "mpc", ("dt_s", "fast_learning_rate", "window_m", "social_grid_m"))
        _non_negative(self, "mpc", ("w_goal", "w_terminal", "w_heading", "lambda_obs",
                                    "lambda_soc", "lambda_u", "lambda_du", "inflation_m",
                                    "window_recentre_m", "safety_margin_m"))
        if self.safety_margin_m > self.inflation_m:
            raise ValueError(f"mpc.safety_margin_m: {self.safety_margin_m!r} must not exceed "
                             f"mpc.inflation_m ({self.inflation_m!r}): the obstacle cost "
                             "ends there")


@dataclass(frozen=True)
class ApproachParams:
    """Approach-pose selection around a person or a group."""

    person_distance_m: float = 1.1
    group_margin_m: float = 0.8
    fov_rad: float = 3.49
    lambda_trg: float = 0.3
    samples: int = 72
    on_no_pose: str = "abort"

    def __post_init__(self) -> None:
        _positive(self, "approach", ("person_distance_m", "group_margin_m", "fov_rad",
                                     "lambda_trg"))
        if self.samples < 8:
            raise ValueError(f"approach.samples: {self.samples!r} must be >= 8")
        if self.on_no_pose not in ("abort", "wait"):
            raise ValueError(f"approach.on_no_pose: {self.on_no_pose!r} is not one of abort, wait")


@dataclass(frozen=True)
class PlannerParams:
    """Global path (fast marching) and waypoints."""

    resolution_m: float = 0.1
    cost_slowdown: float = 4.0
    people_slowdown: float = 0.0
    keep_out: bool = True
    people_sight_level: float = 0.3
    waypoint_max_m: float = 3.0
    waypoint_reached_m: float = 0.4
    replan_period_s: float = 1.0

    def __post_init__(self) -> None:
        _positive(self, "planner", ("resolution_m", "waypoint_max_m", "waypoint_reached_m",
                                    "replan_period_s", "people_sight_level"))
        _non_negative(self, "planner", ("cost_slowdown", "people_slowdown"))


@dataclass(frozen=True)
class ModeParams:
    """Goal tolerances and the follow/guide behaviours."""

    goal_tolerance_m: float = 0.15
    yaw_tolerance_rad: float = 0.15
    rotate_gain: float = 1.5
    join_tolerance_m: float = 0.3
    follow_distance_m: float = 1.3
    guide_slow_distance_m: float = 1.8
    guide_wait_distance_m: float = 3.0
    guide_slow_factor: float = 0.4
    intimate_radius_m: float = 0.45
    join_release_m: float = 1.0
    join_target_weight: float = 0.2
    release_level: float = 0.05
    stuck_timeout_s: float = 30.0
    patience_s: float = 5.0  # no progress this long: everyone's space weakens (join_target_weight)
    patience_progress_m: float = 0.5  # ... progress for patience: this much closer to the goal
    memory_s: float = 5.0
    still_memory_s: float = 30.0  # people standing still when last seen: kept this long
    still_speed_mps: float = 0.15  # ... below this speed

    def __post_init__(self) -> None:
        _positive(self, "modes", tuple(f.name for f in fields(self)))
        if self.guide_wait_distance_m <= self.guide_slow_distance_m:
            raise ValueError(
                f"modes.guide_wait_distance_m: {self.guide_wait_distance_m!r} must exceed "
                f"guide_slow_distance_m ({self.guide_slow_distance_m!r})")
        if self.join_target_weight > 1.0:
            raise ValueError(f"modes.join_target_weight: {self.join_target_weight!r} "
                             "must be in (0, 1]")
        if self.still_memory_s < self.memory_s:
            raise ValueError(f"modes.still_memory_s: {self.still_memory_s!r} must be at least "
                             f"memory_s ({self.memory_s!r})")
        if self.patience_s >= self.stuck_timeout_s:
            raise ValueError(f"modes.patience_s: {self.patience_s!r} must be shorter than "
                             f"stuck_timeout_s ({self.stuck_timeout_s!r})")
        if self.guide_slow_factor > 1.0:
            raise ValueError(f"modes.guide_slow_factor: {self.guide_slow_factor!r} "
                             "must be in (0, 1]")


@dataclass(frozen=True)
class NodeParams:
    """Rates, timeouts and topics of the ROS node."""

    rate_hz: float = 10.0
    map_rate_hz: float = 2.0
    tf_timeout_s: float = 0.5
    local_map_timeout_s: float = 2.0
    person_timeout_s: float = 1.5
    stale_abort_s: float = 3.0
    local_map_size_m: float = 8.0

    def __post_init__(self) -> None:
        _positive(self, "node", tuple(f.name for f in fields(self)))


@dataclass(frozen=True)
class NavConfig:
    """All the parameters of social_mpc_nav, by section."""

    mpc: MpcParams = field(default_factory=MpcParams)
    social: SocialParams = field(default_factory=SocialParams)
    approach: ApproachParams = field(default_factory=ApproachParams)
    planner: PlannerParams = field(default_factory=PlannerParams)
    modes: ModeParams = field(default_factory=ModeParams)
    node: NodeParams = field(default_factory=NodeParams)

    @classmethod
    def from_params(cls, params: Mapping | None) -> NavConfig:
        """From the node's private params (a nested dict); unknown keys are an error."""
        params = dict(params or {})
        sections = {f.name: f for f in fields(cls)}
        unknown = sorted(set(params) - set(sections))
        if unknown:
            raise ValueError(f"unknown parameter section(s) {unknown}; known: {sorted(sections)}")
        return cls(**{name: _build(f.default_factory, name, params.get(name, {}))
                      for name, f in sections.items()})


def _build(cls, section: str, values: Mapping):
    if not isinstance(values, Mapping):
        raise ValueError(f"{section}: {values!r} must be a dictionary of parameters")
    known = {f.name: f for f in fields(cls)}
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise ValueError(f"{section}: unknown parameter(s) {unknown}; known: {sorted(known)}")
    kwargs = {}
    for name, value in values.items():
        default = getattr(cls(), name)
        if isinstance(default, bool):
            if not isinstance(value, bool):
                raise ValueError(f"{section}.{name}: {value!r} must be true or false")
        elif isinstance(default, str):
            if not isinstance(value, str):
                raise ValueError(f"{section}.{name}: {value!r} must be a string")
        elif isinstance(default, int):
            if isinstance(value, bool) or not isinstance(value, int):
                raise ValueError(f"{section}.{name}: {value!r} must be an integer")
        else:
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"{section}.{name}: {value!r} must be a number")
            value = float(value)
        kwargs[name] = value
    return cls(**kwargs)


def _positive(obj, section: str, names) -> None:
    for name in names:
        value = getattr(obj, name)
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{section}.{name}: {value!r} must be a finite number > 0")


def _non_negative(obj, section: str, names) -> None:
    for name in names:
        value = getattr(obj, name)
        if not (math.isfinite(value) and value >= 0):
            raise ValueError(f"{section}.{name}: {value!r} must be a finite number >= 0")
