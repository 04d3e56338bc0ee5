"""The gesture server's parameters (``config/gesture.yaml``), read once and validated."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from spring_common.people import FaceHeights

from gesture_generation.planning import TrackingTolerances

BUSY_POLICIES = ("preempt", "reject")


@dataclass(frozen=True)
class GestureConfig:
    """Settings of the gesture server; see ``config/gesture.yaml`` for each field's meaning."""

    motions_param: str = "/play_motion/motions"
    busy_policy: str = "preempt"
    idle_motions: str = "alive_*"
    rest_motion: str = "rest"
    approach_speed_radps: float = 0.5
    approach_min_s: float = 0.5
    goal_tolerance_rad: float = 0.05
    path_tolerance_rad: float = 0.6
    goal_time_tolerance_s: float = 1.5
    takeup_rad: float = 0.05
    joint_state_timeout_s: float = 0.5
    joint_state_wait_s: float = 2.0
    controller_wait_s: float = 5.0
    rate_hz: float = 20.0
    tf_timeout_s: float = 0.5
    person_stale_s: float = 1.0
    face_height: Mapping[str, float] = field(
        default_factory=lambda: {"standing_m": 1.6, "sitting_m": 1.2, "other_m": 1.4}
    )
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
            "joint_state_wait_s",
            "controller_wait_s",
            "rate_hz",
            "tf_timeout_s",
            "person_stale_s",
            "point_hold_s",
            "point_speed_radps",
        )
        for name in positive:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"parameter {name}={value!r}: must be a finite number > 0")
        for name in ("approach_min_s", "path_tolerance_rad", "takeup_rad"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"parameter {name}={value!r}: must be a finite number >= 0")
        pointing = self.pointing
        if (
            not isinstance(pointing, Mapping)
            or not pointing
            or not all(isinstance(k, str) and isinstance(v, str) and k and v
                       for k, v in pointing.items())
        ):
            raise ValueError(
                f"parameter pointing={pointing!r}: must map names to non-empty strings")
        for name in ("motions_param", "rest_motion", "idle_motions", "look_at_topic"):
            if not isinstance(getattr(self, name), str) or not getattr(self, name):
                raise ValueError(
                    f"parameter {name}={getattr(self, name)!r}: must be a non-empty string"
                )
        if not isinstance(self.face_height, Mapping) or set(self.face_height) != {
            "standing_m",
            "sitting_m",
            "other_m",
        }:
            raise ValueError(
                f"parameter face_height={self.face_height!r}: must set exactly standing_m, "
                "sitting_m and other_m (m)"
            )
        try:
            self.face_heights  # noqa: B018 - validates the values
        except (TypeError, ValueError) as err:
            raise ValueError(f"parameter {err}") from None

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> GestureConfig:
        """From the node's private parameters; unknown keys are an error (a typo is not ignored)."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(params) - known)
        if unknown:
            raise ValueError(f"unknown parameters {unknown}; known: {sorted(known)}")
        return cls(**{k: (dict(v) if isinstance(v, Mapping) else v) for k, v in params.items()})

    @property
    def face_heights(self) -> FaceHeights:
        return FaceHeights(**{k: float(v) for k, v in self.face_height.items()})

    @property
    def tolerances(self) -> TrackingTolerances:
        return TrackingTolerances(
            goal_rad=self.goal_tolerance_rad,
            path_rad=self.path_tolerance_rad,
            goal_time_s=self.goal_time_tolerance_s,
            takeup_rad=self.takeup_rad,
        )
