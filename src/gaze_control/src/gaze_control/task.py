"""The lifecycle of one LookAt goal, ROS-free: validation, control ticks, and how it ends.

The ROS adapter resolves the target each tick (TF, people) into a point in the robot's base frame,
or ``None`` when it is unavailable, reads the head's joint angles, and calls
:meth:`LookAtTask.tick`; the task answers with the command to send, the feedback, and an
:class:`Outcome` once it is over.

How a goal ends (``Status`` mirrors spring_nvb_msgs/LookAtResult):
- not ``track``: SUCCEEDED once both errors stay within ``tolerance_rad`` for ``settle_ticks``
  ticks; OUT_OF_RANGE once the head holds the limit nearest to a target beyond its range;
  TIMED_OUT when ``timeout`` elapses first.
- ``track``: runs until preempted (PREEMPTED) or its timeout; at the timeout it ends SUCCEEDED,
  or OUT_OF_RANGE if the target is then beyond the head's range (the timeout is the requested
  duration, not a failure).
- any goal: TARGET_LOST when the target has been unavailable for ``lost_timeout_s``.

While a role of higher priority holds the head (a gesture: ``held_by`` given to :meth:`tick`),
the task sends nothing and keeps running: the errors are still measured, but the lost timer and
the settle count do not advance (the head cannot move; settling starts again afterwards); the
goal's timeout still counts. Afterwards it picks up its target again.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from gaze_control.control import HeadCommand, HeadController
from gaze_control.geometry import GazeGeometryError, HeadAngles, wrap_angle


class Status(IntEnum):
    """spring_nvb_msgs/LookAtResult status codes."""

    SUCCEEDED = 0
    TIMED_OUT = 1
    PREEMPTED = 2
    INVALID_GOAL = 3
    OUT_OF_RANGE = 4
    TARGET_LOST = 5
    FAILED = 6


class TargetType(IntEnum):
    """spring_nvb_msgs/LookAtGoal target types."""

    POINT = 0
    PERSON = 1
    GROUP = 2


@dataclass(frozen=True)
class GoalSpec:
    """A LookAt goal, converted from the message (point in ``frame_id``; ids as strings)."""

    target_type: int
    target_id: str = ""
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    frame_id: str = ""
    timeout_s: float = 0.0
    track: bool = False

    def describe(self) -> str:
        if self.target_type == TargetType.PERSON:
            return f"person '{self.target_id}'"
        if self.target_type == TargetType.GROUP:
            return f"group '{self.target_id}'"
        x, y, z = self.point
        return f"point ({x:.2f}, {y:.2f}, {z:.2f}) in '{self.frame_id}'"


def validate_goal(goal: GoalSpec) -> str | None:
    """None for a well-formed goal, else a readable reason (ids and frames are checked later)."""
    if goal.target_type not in tuple(TargetType):
        return (f"target_type {goal.target_type} is not one of TARGET_POINT=0, TARGET_PERSON=1, "
                f"TARGET_GROUP=2")
    if not (math.isfinite(goal.timeout_s) and goal.timeout_s >= 0.0):
        return f"timeout {goal.timeout_s} must be a finite number >= 0 (0 = no timeout)"
    if goal.target_type == TargetType.POINT:
        if not all(math.isfinite(v) for v in goal.point):
            return f"point {tuple(goal.point)} is not finite"
    elif not goal.target_id.strip():
        kind = "person" if goal.target_type == TargetType.PERSON else "group"
        return f"target_id is empty: a {kind} goal needs a ROS4HRI {kind} id"
    return None


@dataclass(frozen=True)
class Outcome:
    """How a goal ended: LookAtResult's fields (errors in rad, duration in s)."""

    status: Status
    message: str
    pan_error: float
    tilt_error: float
    duration_s: float


@dataclass(frozen=True)
class Tick:
    """What one control tick yields: a command (None: hold), the errors, the outcome if over;
    ``held``: the head was held by a higher role (nothing commanded)."""

    command: HeadCommand | None
    pan_error: float
    tilt_error: float
    outcome: Outcome | None = None
    held: bool = False


@dataclass(frozen=True)
class TaskConfig:
    """tolerance_rad: alignment tolerance; settle_ticks: ticks within it to succeed;
    lost_timeout_s: how long a target may be unavailable before TARGET_LOST."""

    tolerance_rad: float = math.radians(1.0)
    settle_ticks: int = 3
    lost_timeout_s: float = 1.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.tolerance_rad) and 0.0 < self.tolerance_rad < 0.5):
            raise ValueError(f"tolerance_rad: {self.tolerance_rad!r} must be in (0, 0.5) rad")
        if not (isinstance(self.settle_ticks, int) and self.settle_ticks >= 1):
            raise ValueError(f"settle_ticks: {self.settle_ticks!r} must be an integer >= 1")
        if not (math.isfinite(self.lost_timeout_s) and self.lost_timeout_s > 0.0):
            raise ValueError(f"lost_timeout_s: {self.lost_timeout_s!r} must be a finite number > 0")


def _deg(a: float) -> str:
    return f"{math.degrees(a):.1f} deg"


class LookAtTask:
    """One goal in progress. Create it when the goal is accepted, tick it at the control rate."""

    def __init__(self, goal: GoalSpec, controller: HeadController, config: TaskConfig,
                 start_s: float) -> None:
        self.goal = goal
        self.controller = controller
        self.config = config
        self.start_s = start_s
        self.last_seen_s = start_s
        self.errors = (math.nan, math.nan)
        self.held_s = 0.0  # how long a higher role held the head during this goal (s)
        self._ideal: HeadAngles | None = None
        self._settled = 0
        self._last_tick_s = start_s
        self._held = False
        controller.reset()

    def elapsed(self, now_s: float) -> float:
        return max(now_s - self.start_s, 0.0)

    def _end(self, status: Status, message: str, now_s: float) -> Outcome:
        pan_err, tilt_err = (0.0 if math.isnan(e) else e for e in self.errors)
        return Outcome(status, message, pan_err, tilt_err, self.elapsed(now_s))

    def _solve(self, point: Sequence[float] | None) -> tuple[HeadAngles | None, str]:
        """The head angles that look at ``point`` (base frame), or None and why not."""
        if point is None:
            return None, "not available"
        try:
            return self.controller.kin.solve(np.asarray(point, dtype=float),
                                             start=self._ideal), ""
        except GazeGeometryError as err:
            return None, str(err)

    def preempt(self, now_s: float) -> Outcome:
        return self._end(Status.PREEMPTED, f"preempted while looking at {self.goal.describe()}",
                         now_s)

    def fail(self, status: Status, message: str, now_s: float) -> Outcome:
        return self._end(status, message, now_s)

    def _range_note(self, ideal: HeadAngles) -> str:
        kin = self.controller.kin
        notes = []
        for name, joint, angle in (("pan", kin.pan, ideal.pan), ("tilt", kin.tilt, ideal.tilt)):
            if not joint.within(angle):
                limit = joint.upper if angle > joint.upper else joint.lower
                notes.append(f"{name} {_deg(angle)} is beyond the {name} limit {_deg(limit)}")
        return "; ".join(notes)

    def tick(self, now_s: float, target: Sequence[float] | None, current: HeadAngles,
             dt: float, remembered: Sequence[float] | None = None, held_by: str = "") -> Tick:
        """Advance the goal; ``target`` is the point in the base frame, None if unavailable.

        While it is unavailable the head turns to ``remembered`` (where the target was last
        seen, in the base frame now) if given: a person lost from the camera's view while the
        robot turns comes back into it; TARGET_LOST still ends the goal after lost_timeout_s.
        ``held_by`` (non-empty: why) says a higher role holds the head: see :meth:`_held_tick`.

        Example::

            tick = task.tick(now, target, head, 0.05, held_by="head held by gesture (...)")
            tick.command, tick.held   # None, True
        """
        since, self._last_tick_s = self._last_tick_s, now_s
        if held_by:
            return self._held_tick(now_s, since, target, current, held_by)
        if self._held:  # the head is back: what the controller remembers is stale
            self._held = False
            self.controller.reset()
        goal, cfg = self.goal, self.config
        ideal, reason = self._solve(target)
        if ideal is None:
            if now_s - self.last_seen_s >= cfg.lost_timeout_s:
                out = self._end(Status.TARGET_LOST,
                                f"lost {goal.describe()}: {reason} for "
                                f"{now_s - self.last_seen_s:.1f} s", now_s)
                return Tick(None, *self.errors, out)
            searched, _ = self._solve(remembered)  # None: hold the head where it is
            command = None if searched is None else self.controller.step(searched, current, dt)
            return Tick(command, *self.errors)
        self.last_seen_s = now_s
        self._ideal = ideal
        command = self.controller.step(ideal, current, dt)
        self.errors = (wrap_angle(ideal.pan - current.pan), ideal.tilt - current.tilt)
        reachable = self.controller.setpoint(ideal, current)
        in_range = self.controller.kin.within_limits(ideal.pan, ideal.tilt)
        at_setpoint = max(abs(reachable.pan - current.pan),
                          abs(reachable.tilt - current.tilt)) <= cfg.tolerance_rad
        self._settled = self._settled + 1 if at_setpoint else 0
        settled = self._settled >= cfg.settle_ticks
        timed_out = goal.timeout_s > 0.0 and self.elapsed(now_s) >= goal.timeout_s
        what = goal.describe()
        out = None
        if not goal.track and settled:
            if in_range:
                out = self._end(Status.SUCCEEDED, f"looking at {what}", now_s)
            else:
                out = self._end(Status.OUT_OF_RANGE,
                                f"{what} is out of the head's range ({self._range_note(ideal)}); "
                                f"holding the nearest reachable pose", now_s)
        elif timed_out:
            if goal.track and not in_range:
                out = self._end(Status.OUT_OF_RANGE,
                                f"tracked {what} for {goal.timeout_s:.1f} s; it ended out of the "
                                f"head's range ({self._range_note(ideal)})", now_s)
            elif goal.track:
                out = self._end(Status.SUCCEEDED, f"tracked {what} for {goal.timeout_s:.1f} s",
                                now_s)
            else:
                held = f"; the head was held {self.held_s:.1f} s" if self.held_s > 0 else ""
                out = self._end(Status.TIMED_OUT,
                                f"not aligned with {what} after {goal.timeout_s:.1f} s (pan error "
                                f"{_deg(self.errors[0])}, tilt error {_deg(self.errors[1])}{held})",
                                now_s)
        return Tick(command, *self.errors, out)

    def _held_tick(self, now_s: float, since_s: float, target: Sequence[float] | None,
                   current: HeadAngles, held_by: str) -> Tick:
        """A tick while a higher role holds the head: no command; the errors are measured; the
        lost timer and the settle count stand still; the goal's timeout still ends it."""
        self._held = True
        held = max(now_s - since_s, 0.0)
        self.held_s += held
        self.last_seen_s += held  # the time held does not count as lost
        self._settled = 0
        ideal, _ = self._solve(target)
        if ideal is not None:
            self.last_seen_s = now_s
            self._ideal = ideal
            self.errors = (wrap_angle(ideal.pan - current.pan), ideal.tilt - current.tilt)
        goal = self.goal
        out = None
        if goal.timeout_s > 0.0 and self.elapsed(now_s) >= goal.timeout_s:
            what, note = goal.describe(), f"{held_by}; held {self.held_s:.1f} s in all"
            if goal.track:
                out = self._end(Status.SUCCEEDED, f"tracked {what} for {goal.timeout_s:.1f} s "
                                f"({note})", now_s)
            else:
                out = self._end(Status.TIMED_OUT, f"not aligned with {what} after "
                                f"{goal.timeout_s:.1f} s: {note}", now_s)
        return Tick(None, *self.errors, out, held=True)
