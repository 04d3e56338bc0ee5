"""The gesture server's parameters (``config/gesture.yaml``), read once and validated."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from gesture_generation.planning import TrackingTolerances

BUSY_POLICIES = ("preempt", "reject")


@dataclass(frozen=True)
class GestureConfig:
    """Settings of the gesture server; see ``config/gesture.yaml`` for each field's meaning."""

    motions_param: str = "/play_motion/motions"
    controllers: Mapping[str, str] = field(
        default_factory=lambda: {
            "arm_left_controller": "arm_left_",
            "arm_right_controller": "arm_right_",
            "head_controller": "head_",
        }
    )
    busy_policy: str = "preempt"
    rest_motion: str = "rest"
    approach_speed_radps: float = 0.5
    approach_min_s: float = 0.5
    goal_tolerance_rad: float = 0.05
    path_tolerance_rad: float = 0.6
    goal_time_tolerance_s: float = 1.5
    joint_state_timeout_s: float = 0.5
    rate_hz: float = 20.0
    tf_timeout_s: float = 0.5
    person_frame_prefix: str = "person_"
    person_target_height_m: float = 1.2
    pointing: Mapping[str, str] = field(
        default_factory=lambda: {
            "point_right": "hand_right_link",
            "point_left": "hand_left_link",
        }
    )
    point_hold_s: float = 2.0
    point_speed_radps: float = 0.8
    look_at_topic: str = "/robot_face/look_at"

    def __post_init__(self) -> None:
        if self.busy_policy not in BUSY_POLICIES:
            raise ValueError(
                f"parameter busy_policy={self.busy_policy!r}: allowed values are {BUSY_POLICIES}"
            )
        positive = (
            "approach_speed_radps",
            "goal_tolerance_rad",
            "goal_time_tolerance_s",
            "joint_state_timeout_s",
            "rate_hz",
            "tf_timeout_s",
            "point_hold_s",
            "point_speed_radps",
        )
        for name in positive:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"parameter {name}={value!r}: must be a finite number > 0")
        for name in ("approach_min_s", "path_tolerance_rad", "person_target_height_m"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"parameter {name}={value!r}: must be a finite number >= 0")
        for name in ("controllers", "pointing"):
            value = getattr(self, name)
            if (
                not isinstance(value, Mapping)
                or not value
                or not all(
                    isinstance(k, str) and isinstance(v, str) and k and v for k, v in value.items()
                )
            ):
                raise ValueError(f"parameter {name}={value!r}: must map names to non-empty strings")
        for name in ("motions_param", "rest_motion", "person_frame_prefix", "look_at_topic"):
            if not isinstance(getattr(self, name), str) or not getattr(self, name):
                raise ValueError(
                    f"parameter {name}={getattr(self, name)!r}: must be a non-empty string"
                )

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> GestureConfig:
        """From the node's private parameters; unknown keys are an error (a typo is not ignored)."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(params) - known)
        if unknown:
            raise ValueError(f"unknown parameters {unknown}; known: {sorted(known)}")
        return cls(**{k: (dict(v) if isinstance(v, Mapping) else v) for k, v in params.items()})

    @property
    def tolerances(self) -> TrackingTolerances:
        return TrackingTolerances(
            goal_rad=self.goal_tolerance_rad,
            path_rad=self.path_tolerance_rad,
            goal_time_s=self.goal_time_tolerance_s,
        )
