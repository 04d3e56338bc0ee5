"""ARI's animated eyes, simulated (ROS-free).

The eyes turn towards a look-at point given in the eyes' own frame (``sellion_link``: x forward,
y left, z up), within an eye range (yaw and pitch limits relative to the head), at a saturating
speed: ``rate = clip(gain * error, -max_speed, max_speed)`` per axis. Where they look is the
point at the target's distance along the current gaze direction: the fake ARI publishes it as
TF ``current_gaze_target``. Without a target the eyes return to straight ahead at a rest
distance.

Example::

    eyes = Eyes(EyesConfig())
    eyes.step(0.02, target_xyz=(2.0, 0.5, 0.0))
    eyes.gaze_point()      # in the eyes' frame
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class EyesConfig:
    """Eye range (rad, relative to the head), speed (rad/s), gain (1/s), rest distance (m)."""

    max_yaw_rad: float = 0.35
    max_pitch_rad: float = 0.25
    max_speed_radps: float = 6.0
    gain_per_s: float = 20.0
    rest_distance_m: float = 1.5

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"eyes.{name}={value!r} must be a finite number > 0")


class Eyes:
    """Gaze direction (yaw, pitch) in the eyes' frame and the looked-at distance."""

    def __init__(self, config: EyesConfig | None = None) -> None:
        self.config = config or EyesConfig()
        self.yaw = 0.0
        self.pitch = 0.0
        self.distance = self.config.rest_distance_m
        self.saturated = False  # the target lies outside the eye range

    def desired(self, target_xyz: Sequence[float] | None) -> tuple[float, float, float]:
        """(yaw, pitch, distance) the eyes aim for: the target's direction within the range."""
        cfg = self.config
        if target_xyz is None:
            self.saturated = False
            return 0.0, 0.0, cfg.rest_distance_m
        x, y, z = (float(v) for v in target_xyz)
        distance = math.sqrt(x * x + y * y + z * z)
        if not math.isfinite(distance) or distance < 1e-6:
            self.saturated = False
            return 0.0, 0.0, cfg.rest_distance_m
        yaw = math.atan2(y, x)
        pitch = math.atan2(z, math.hypot(x, y))
        clamped_yaw = min(max(yaw, -cfg.max_yaw_rad), cfg.max_yaw_rad)
        clamped_pitch = min(max(pitch, -cfg.max_pitch_rad), cfg.max_pitch_rad)
        self.saturated = clamped_yaw != yaw or clamped_pitch != pitch
        return clamped_yaw, clamped_pitch, distance

    def step(self, dt_s: float, target_xyz: Sequence[float] | None) -> None:
        """Turns towards ``target_xyz`` (eyes' frame, m) for ``dt_s`` seconds; None: rest."""
        yaw, pitch, distance = self.desired(target_xyz)
        cfg = self.config
        limit = cfg.max_speed_radps * dt_s
        gain = min(cfg.gain_per_s * dt_s, 1.0)
        self.yaw += min(max(gain * (yaw - self.yaw), -limit), limit)
        self.pitch += min(max(gain * (pitch - self.pitch), -limit), limit)
        self.distance = distance

    def gaze_point(self) -> tuple[float, float, float]:
        """Where the eyes look, in the eyes' frame (m)."""
        cp = math.cos(self.pitch)
        return (self.distance * cp * math.cos(self.yaw), self.distance * cp * math.sin(self.yaw),
                self.distance * math.sin(self.pitch))
