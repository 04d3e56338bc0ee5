"""The PAL-style gaze manager, ROS-free: the eyes look first, the head follows when it must.

A ``/look_at`` point is passed to the eyes at once (the adapter republishes it on
``/robot_face/look_at``). Each tick the manager gets where the eyes actually look (TF
``current_gaze_target``, as a point in the base frame) and the head's joint angles; the eye offset
is the angle between the eyes' centre direction (the gaze link's x axis) and that point.

- offset <= ``follow_threshold_rad``: a small shift, the eyes alone handle it; the head stays.
- ``follow_threshold_rad`` < offset <= ``eye_range_rad``: if it stays off-centre for
  ``follow_delay_s``, the head turns toward the point (the eyes, fixed on it, come back to centre).
- offset > ``eye_range_rad``: beyond what the eyes should hold; the head turns at once.

The head stops following once it points at the gaze target within ``recenter_tolerance_rad``
(or holds the limit nearest to it). While ``head_free`` is False (a role of higher priority, a
LookAt goal or a gesture, holds the head: see /robot/ownership) the manager sends nothing and
forgets its timers.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gaze_control.control import HeadCommand, HeadController
from gaze_control.geometry import GazeGeometryError, HeadAngles


class ManagerState(enum.Enum):
    IDLE = "idle"  # eyes centred enough, or nothing to look at
    WAITING = "waiting"  # eyes off-centre, head follows after the delay
    FOLLOWING = "following"  # head turning toward the gaze target
    YIELDED = "yielded"  # a higher role (LookAt goal, gesture) holds the head


@dataclass(frozen=True)
class ManagerConfig:
    """Thresholds of the eyes-then-head policy (rad, s)."""

    eye_range_rad: float = 0.30
    follow_threshold_rad: float = math.radians(8.0)
    follow_delay_s: float = 1.0
    recenter_tolerance_rad: float = math.radians(2.0)

    def __post_init__(self) -> None:
        for name in ("eye_range_rad", "follow_threshold_rad", "recenter_tolerance_rad"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 < value < math.pi / 2):
                raise ValueError(f"{name}: {value!r} must be in (0, pi/2) rad")
        if not (math.isfinite(self.follow_delay_s) and self.follow_delay_s >= 0.0):
            raise ValueError(f"follow_delay_s: {self.follow_delay_s!r} must be a finite "
                             "number >= 0")
        if self.follow_threshold_rad > self.eye_range_rad:
            raise ValueError(f"follow_threshold_rad ({self.follow_threshold_rad!r}) must not "
                             f"exceed eye_range_rad ({self.eye_range_rad!r})")
        if self.recenter_tolerance_rad >= self.follow_threshold_rad:
            raise ValueError(f"recenter_tolerance_rad ({self.recenter_tolerance_rad!r}) must be "
                             f"below follow_threshold_rad ({self.follow_threshold_rad!r})")


@dataclass(frozen=True)
class ManagerTick:
    """A tick's answer: the head command (None: leave the head alone), state and eye offset."""

    command: HeadCommand | None
    state: ManagerState
    eye_offset_rad: float


class GazeManager:
    """Decides, tick by tick, whether the head should follow the eyes."""

    def __init__(self, config: ManagerConfig, controller: HeadController) -> None:
        self.config = config
        self.controller = controller
        self.state = ManagerState.IDLE
        self._off_since: float | None = None

    def eye_offset(self, gaze_point: Sequence[float], head: HeadAngles) -> float:
        """Angle (rad) between the eyes' centre direction and the gaze point."""
        yaw, pitch = self.controller.kin.gaze_error(np.asarray(gaze_point, float), head.pan,
                                                    head.tilt)
        # angle between the x axis and the direction (yaw, pitch)
        return math.acos(max(-1.0, min(1.0, math.cos(yaw) * math.cos(pitch))))

    def _to(self, state: ManagerState) -> None:
        if state != self.state and state != ManagerState.FOLLOWING:
            self.controller.reset()
        if state in (ManagerState.IDLE, ManagerState.YIELDED):
            self._off_since = None
        self.state = state

    def tick(self, now_s: float, gaze_point: Sequence[float] | None, head: HeadAngles,
             dt: float, head_free: bool = True) -> ManagerTick:
        """One control tick; ``gaze_point``: where the eyes look (base frame), None if unknown."""
        if not head_free:
            self._to(ManagerState.YIELDED)
            return ManagerTick(None, self.state, math.nan)
        if gaze_point is None:
            self._to(ManagerState.IDLE)
            return ManagerTick(None, self.state, math.nan)
        try:
            offset = self.eye_offset(gaze_point, head)
            ideal = self.controller.kin.solve(np.asarray(gaze_point, float), start=head)
        except GazeGeometryError:
            self._to(ManagerState.IDLE)
            return ManagerTick(None, self.state, math.nan)
        cfg = self.config
        if self.state in (ManagerState.IDLE, ManagerState.YIELDED, ManagerState.WAITING):
            if offset > cfg.eye_range_rad:
                self._to(ManagerState.FOLLOWING)
            elif offset > cfg.follow_threshold_rad:
                if self._off_since is None:
                    self._off_since = now_s
                    self._to(ManagerState.WAITING)
                if now_s - self._off_since >= cfg.follow_delay_s:
                    self._to(ManagerState.FOLLOWING)
            else:
                self._to(ManagerState.IDLE)
        if self.state != ManagerState.FOLLOWING:
            return ManagerTick(None, self.state, offset)
        reachable = self.controller.setpoint(ideal, head)
        if max(abs(reachable.pan - head.pan),
               abs(reachable.tilt - head.tilt)) <= cfg.recenter_tolerance_rad:
            self._to(ManagerState.IDLE)
            return ManagerTick(None, self.state, offset)
        return ManagerTick(self.controller.step(ideal, head, dt), self.state, offset)
