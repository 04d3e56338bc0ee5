"""People as the rest of the stack sees them (ROS-free).

`TrackedPerson` is what `spring_common.ros_people.PeopleListener` hands out: a person's pose in
the reference frame (`map`), an estimated velocity, posture, engagement and speaking state.
`ConstantVelocityEstimator` turns the time series of poses read from TF (`person_<id>` frames
carry poses only, REP-155) into a velocity, by a least-squares line over a short window.

`Posture` and `Engagement` mirror hri_msgs/BodyPosture and hri_msgs/EngagementLevel so that
ROS-free cores (simulator, planners) can use the same codes without importing messages.

Example:
    >>> est = ConstantVelocityEstimator(window_s=1.0)
    >>> for k in range(5):
    ...     est.add(0.1 * k, 0.05 * k, 0.0, 0.0)
    >>> round(est.velocity()[0], 3)
    0.5
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from enum import IntEnum

import numpy as np


class Posture(IntEnum):
    """hri_msgs/BodyPosture codes."""

    OTHER = 0
    STANDING = 1
    SITTING = 2
    CROUCHING = 3
    LAYING = 4


@dataclass(frozen=True)
class FaceHeights:
    """Height of a person's face above the floor (m) by posture; ``other_m`` for the rest.

    Gaze and gestures aim at a person there, above the ground position of ``person_<id>``."""

    standing_m: float = 1.6
    sitting_m: float = 1.2
    other_m: float = 1.4

    def __post_init__(self) -> None:
        for name in ("standing_m", "sitting_m", "other_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 < value < 3.0):
                raise ValueError(f"face_height.{name}: {value!r} must be in (0, 3) m")

    def of(self, posture: Posture) -> float:
        if posture == Posture.STANDING:
            return self.standing_m
        if posture == Posture.SITTING:
            return self.sitting_m
        return self.other_m


class Engagement(IntEnum):
    """hri_msgs/EngagementLevel codes."""

    UNKNOWN = 0
    DISENGAGED = 1
    ENGAGING = 2
    ENGAGED = 3
    DISENGAGING = 4


@dataclass
class TrackedPerson:
    """One tracked person, in the listener's reference frame (SI units, radians).

    `last_seen_s` is the stamp (ROS time, s) of the newest `person_<id>` transform; a person is
    fresh while `now - last_seen_s <= stale_after_s`. Ids are "" until their topic has been heard.
    """

    id: str
    x: float
    y: float
    yaw: float
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0
    posture: Posture = Posture.STANDING
    engagement: Engagement = Engagement.UNKNOWN
    speaking: bool = False
    last_seen_s: float = 0.0
    body_id: str = ""
    face_id: str = ""
    voice_id: str = ""
    anonymous: bool = False
    location_confidence: float = 1.0
    group_id: str | None = None

    @property
    def xy(self) -> tuple[float, float]:
        return (self.x, self.y)

    @property
    def speed_mps(self) -> float:
        return math.hypot(self.vx, self.vy)

    def predict_xy(self, dt_s: float) -> tuple[float, float]:
        """Position after `dt_s` seconds at constant velocity."""
        return (self.x + self.vx * dt_s, self.y + self.vy * dt_s)


def wrap_angle(a):
    """Angle (float or numpy array, rad) wrapped into [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class ConstantVelocityEstimator:
    """Velocity of one person from timestamped poses: least-squares slope over a window.

    Samples older than `window_s` behind the newest one are dropped; a sample not newer than the
    last one is ignored (repeated TF stamps); a jump back in time (> `window_s`, e.g. a restarted
    simulation) resets the history. With fewer than two samples the velocity is zero.

    Args:
        window_s: length of the fitting window (s), default 0.5.
        max_samples: cap on the kept samples, default 50.
    """

    def __init__(self, window_s: float = 0.5, max_samples: int = 50) -> None:
        if not (math.isfinite(window_s) and window_s > 0.0):
            raise ValueError(f"window_s: {window_s!r} must be a finite number > 0")
        if max_samples < 2:
            raise ValueError(f"max_samples: {max_samples!r} must be >= 2")
        self.window_s = window_s
        self._samples: deque[tuple[float, float, float, float]] = deque(maxlen=max_samples)

    def __len__(self) -> int:
        return len(self._samples)

    def reset(self) -> None:
        self._samples.clear()

    def add(self, t_s: float, x: float, y: float, yaw: float) -> bool:
        """Add a pose sample; returns False (and keeps nothing) for a non-finite or stale one."""
        if not all(math.isfinite(v) for v in (t_s, x, y, yaw)):
            return False
        if self._samples:
            t_last = self._samples[-1][0]
            if t_s < t_last - self.window_s:
                self._samples.clear()
            elif t_s <= t_last:
                return False
            else:
                # unwrap yaw against the previous sample so the slope sees no 2*pi jump
                yaw = self._samples[-1][3] + wrap_angle(yaw - self._samples[-1][3])
        self._samples.append((t_s, x, y, yaw))
        while self._samples and self._samples[0][0] < t_s - self.window_s:
            self._samples.popleft()
        return True

    def velocity(self) -> tuple[float, float, float]:
        """(vx, vy, omega) in m/s and rad/s; zeros with fewer than two samples."""
        if len(self._samples) < 2:
            return (0.0, 0.0, 0.0)
        s = np.asarray(self._samples, dtype=float)
        t = s[:, 0] - s[:, 0].mean()
        denom = float(t @ t)
        if denom <= 0.0:
            return (0.0, 0.0, 0.0)
        slopes = t @ (s[:, 1:] - s[:, 1:].mean(axis=0)) / denom
        return (float(slopes[0]), float(slopes[1]), float(slopes[2]))
