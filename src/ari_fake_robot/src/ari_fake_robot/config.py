"""The fake ARI's own parameters (``config/fake_ari.yaml``), read once and validated (ROS-free).

People, perception and their publishing have their own section (``~people``, read by
``ari_fake_robot.people_params.PeopleConfig``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from ari_fake_robot.camera import CameraParams
from ari_fake_robot.eyes import EyesConfig
from ari_fake_robot.local_grid import LocalGridConfig


def _section(cls: type, data: Mapping[str, Any] | None, owner: str) -> Any:
    data = dict(data or {})
    known = {f.name: f for f in fields(cls)}
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise ValueError(f"{owner}: unknown parameter(s) {unknown}; allowed: {sorted(known)}")
    values = {}
    for key, value in data.items():
        wanted = known[key].type
        if wanted in ("float", float) and isinstance(value, int | float) \
                and not isinstance(value, bool):
            value = float(value)
        elif wanted in ("int", int) and not (isinstance(value, int)
                                               and not isinstance(value, bool)):
            raise ValueError(f"{owner}.{key}: {value!r} must be an integer")
        elif wanted in ("float", float):
            raise ValueError(f"{owner}.{key}: {value!r} must be a number")
        values[key] = value
    try:
        return cls(**values)
    except ValueError as err:
        raise ValueError(f"{owner}: {err}") from err


@dataclass(frozen=True)
class FakeAriConfig:
    """See ``config/fake_ari.yaml`` for every field's meaning, unit and default."""

    world_file: str
    rate_hz: float = 50.0
    people_rate_hz: float = 10.0
    local_grid_rate_hz: float = 5.0
    seed: int = 0
    odom_noise_linear: float = 0.0
    odom_noise_angular: float = 0.0
    collision_report_period_s: float = 1.0
    look_at_timeout_s: float = 0.0
    hold_timeline: bool = False
    initial_joints: Mapping[str, float] = field(default_factory=dict)
    local_grid: LocalGridConfig = field(default_factory=LocalGridConfig)
    eyes: EyesConfig = field(default_factory=EyesConfig)
    camera: CameraParams = field(default_factory=CameraParams)

    def __post_init__(self) -> None:
        if not isinstance(self.world_file, str) or not self.world_file:
            raise ValueError(f"world_file: {self.world_file!r} must name a world file "
                             "(spring_bringup/worlds/*.yaml)")
        for name in ("rate_hz", "people_rate_hz", "local_grid_rate_hz"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name}: {value!r} must be a finite number > 0")
        for name in ("odom_noise_linear", "odom_noise_angular", "collision_report_period_s",
                     "look_at_timeout_s"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ValueError(f"{name}: {value!r} must be a finite number >= 0")
        for joint, value in self.initial_joints.items():
            if not isinstance(value, int | float) or not math.isfinite(value):
                raise ValueError(f"initial_joints.{joint}: {value!r} must be a finite number")

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> FakeAriConfig:
        """From the node's private parameters (``~``); ``people`` is left to PeopleConfig."""
        data = {k: v for k, v in dict(params).items() if k != "people"}
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"fake_ari: unknown parameter(s) {unknown}; allowed: "
                             f"{sorted(known | {'people'})}")
        if "world_file" not in data:
            raise ValueError("world_file: missing; set ~world_file to a world file "
                             "(fake_ari.launch does, from its `world` argument)")
        for key in ("rate_hz", "people_rate_hz", "local_grid_rate_hz", "odom_noise_linear",
                    "odom_noise_angular", "collision_report_period_s", "look_at_timeout_s"):
            if key in data:
                value = data[key]
                if isinstance(value, bool) or not isinstance(value, int | float):
                    raise ValueError(f"{key}: {value!r} must be a number")
                data[key] = float(value)
        if "hold_timeline" in data and not isinstance(data["hold_timeline"], bool):
            raise ValueError(f"hold_timeline: {data['hold_timeline']!r} must be true or false")
        if "seed" in data and (isinstance(data["seed"], bool) or not isinstance(data["seed"], int)):
            raise ValueError(f"seed: {data['seed']!r} must be an integer")
        for key in ("controllers", "initial_joints"):
            if key in data and not isinstance(data[key], Mapping):
                raise ValueError(f"{key}: {data[key]!r} must be a mapping")
        data["local_grid"] = _section(LocalGridConfig, data.get("local_grid"), "local_grid")
        data["eyes"] = _section(EyesConfig, data.get("eyes"), "eyes")
        data["camera"] = _section(CameraParams, data.get("camera"), "camera")
        return cls(**data)
