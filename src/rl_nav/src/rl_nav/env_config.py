"""The environment's settings (``config/env.yaml``), as dataclasses with documented defaults.

Every key is checked: an unknown key (a typo) or a bad value fails at load, naming the key, so an
experiment never silently runs with a default. Penalties are positive magnitudes; the reward
subtracts them (`env.py`'s module docstring has the reward table).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import yaml

DEFAULT_PATH = Path(__file__).resolve().parents[2] / "config" / "env.yaml"
PEOPLE_SOURCES = ("true", "perceived")
OBSTACLE_SOURCES = ("static_map", "range_sensor")
GOAL_POINTS = ("waypoint", "final")
T = TypeVar("T")


@dataclass(frozen=True)
class ControlConfig:
    """One env step = ``period_s`` of simulated time, in ``substeps`` `Simulation.step` calls
    (people and perception advance per substep; the base always at the simulation's rate)."""

    period_s: float = 0.2
    substeps: int = 2
    allow_reverse: bool = False   # continuous actions: v from the base's min_linear, else from 0


@dataclass(frozen=True)
class ObservationConfig:
    """The robot-centric grid: ``size_m`` square at ``resolution_m`` (32 x 32 by default);
    channel 0 from the static map (what the robot's /map gives) or the simulated range sensor
    (``range_m``); people channels from ground truth or perception; the goal input is the global
    path's waypoint or the final goal (`rl_nav.observation`)."""

    size_m: float = 6.4
    resolution_m: float = 0.2
    obstacles: str = "static_map"     # or "range_sensor" (the local grid; about 1.1x slower)
    range_m: float = 3.2
    goal: str = "waypoint"            # or "final"
    people_source: str = "true"       # "true": simulated people; "perceived": the camera's tracks
    velocity_channels: bool = True    # channels 2-3: people's (vx, vy) in the robot frame
    max_person_speed_mps: float = 1.5  # velocity channels are v / this, clipped to [-1, 1]
    max_goal_distance_m: float = 30.0  # the goal distance is clipped to this (the space's bound)


@dataclass(frozen=True)
class TerminationConfig:
    goal_tolerance_m: float = 0.3
    heading_tolerance_rad: float | None = None   # None: the goal's heading is not required
    max_steps: int = 300                         # truncation (60 s at 0.2 s)


@dataclass(frozen=True)
class RewardConfig:
    """Weights per env step (penalties as positive magnitudes)."""

    progress: float = 1.0              # per metre of distance to the goal gained
    success_bonus: float = 10.0
    collision_penalty: float = 10.0
    intimate_penalty: float = 0.25     # times depth into the intimate zone (0..1)
    personal_penalty: float = 0.03     # times depth into the personal ring (0..1)
    time_penalty: float = 0.01
    smoothness_penalty: float = 0.01   # times |dv|/v_range + |dw|/w_range
    intimate_radius_m: float = 0.45    # edge-to-edge distance robot disc to person disc
    personal_radius_m: float = 1.2


@dataclass(frozen=True)
class EnvConfig:
    control: ControlConfig = field(default_factory=ControlConfig)
    observation: ObservationConfig = field(default_factory=ObservationConfig)
    termination: TerminationConfig = field(default_factory=TerminationConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)

    def __post_init__(self) -> None:
        c, o, t, r = self.control, self.observation, self.termination, self.reward
        _require(c.period_s > 0 and c.substeps >= 1, "control: need period_s > 0, substeps >= 1")
        for name in ("size_m", "resolution_m", "range_m", "max_person_speed_mps",
                     "max_goal_distance_m"):
            _require(getattr(o, name) > 0, f"observation.{name} must be > 0")
        _require(o.people_source in PEOPLE_SOURCES,
                 f"observation.people_source: {o.people_source!r} not in {PEOPLE_SOURCES}")
        _require(o.obstacles in OBSTACLE_SOURCES,
                 f"observation.obstacles: {o.obstacles!r} not in {OBSTACLE_SOURCES}")
        _require(o.goal in GOAL_POINTS, f"observation.goal: {o.goal!r} not in {GOAL_POINTS}")
        _require(not (o.velocity_channels and o.people_source == "perceived"),
                 "observation: velocity_channels need people_source 'true' (tracks carry no "
                 "velocity)")
        _require(t.goal_tolerance_m > 0 and t.max_steps >= 1,
                 "termination: need goal_tolerance_m > 0, max_steps >= 1")
        _require(t.heading_tolerance_rad is None or t.heading_tolerance_rad > 0,
                 "termination.heading_tolerance_rad must be > 0 or null")
        for f in dataclasses.fields(r):
            _require(getattr(r, f.name) >= 0, f"reward.{f.name} must be >= 0 (penalties are "
                     "magnitudes)")
        _require(0 < r.intimate_radius_m < r.personal_radius_m,
                 "reward: need 0 < intimate_radius_m < personal_radius_m")

    @property
    def n_channels(self) -> int:
        return 4 if self.observation.velocity_channels else 2

    def check_rate(self, rate_hz: float) -> None:
        """Each substep must be whole simulation ticks (the base steps at 1/rate_hz)."""
        ticks = self.control.period_s / self.control.substeps * rate_hz
        _require(abs(ticks - round(ticks)) < 1e-6 and round(ticks) >= 1,
                 f"control: period_s / substeps = {self.control.period_s / self.control.substeps}"
                 f" s is not a whole number of simulation ticks at {rate_hz} Hz")


def load_env_config(path: str | Path | None = None) -> EnvConfig:
    """Read ``env.yaml`` (default: the package's); missing keys keep their defaults."""
    path = Path(path) if path is not None else DEFAULT_PATH
    data = yaml.safe_load(path.read_text()) or {}
    return env_config_from_mapping(data, str(path))


def env_config_from_mapping(data: Any, source: str = "<mapping>") -> EnvConfig:
    sections = {f.name: f.type for f in dataclasses.fields(EnvConfig)}
    _check_keys(data, sections, source)
    classes = {"control": ControlConfig, "observation": ObservationConfig,
               "termination": TerminationConfig, "reward": RewardConfig}
    try:
        return EnvConfig(**{name: _section(cls, data.get(name), f"{source}: {name}")
                            for name, cls in classes.items()})
    except ValueError as err:
        raise ValueError(f"{source}: {err}") from err


def _section(cls: type[T], data: Any, where: str) -> T:
    if data is None:
        return cls()
    fields = {f.name: f for f in dataclasses.fields(cls)}
    _check_keys(data, fields, where)
    out = {}
    for key, value in data.items():
        default = fields[key].default
        if isinstance(default, bool):
            ok = isinstance(value, bool)
        elif isinstance(default, int):
            ok = isinstance(value, int) and not isinstance(value, bool)
        elif isinstance(default, float) or default is None:
            ok = (value is None and default is None) or (
                isinstance(value, int | float) and not isinstance(value, bool)
                and math.isfinite(value))
        else:
            ok = isinstance(value, type(default))
        if not ok:
            raise ValueError(f"{where}.{key}: {value!r} is not a valid {type(default).__name__}")
        out[key] = float(value) if isinstance(default, float) and value is not None else value
    return cls(**out)


def _check_keys(data: Any, allowed: dict, where: str) -> None:
    if not isinstance(data, dict):
        raise ValueError(f"{where}: expected a mapping, got {data!r}")
    unknown = sorted(set(data) - set(allowed))
    if unknown:
        raise ValueError(f"{where}: unknown key '{unknown[0]}'; allowed: {', '.join(allowed)}")


def _require(ok: bool, message: str) -> None:
    if not ok:
        raise ValueError(message)
