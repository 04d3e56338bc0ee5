"""Joint trajectory execution for the head and the arms, simulated (ROS-free, numpy).

`JointGroupSim` stands in for one of ARI's ``joint_trajectory_controller`` instances
(``head_controller``, ``arm_left_controller``, ``arm_right_controller``). A goal is a list of
waypoints (time from start, positions) for some of the group's joints, like a
``trajectory_msgs/JointTrajectory``:

- the goal is validated as a whole (`TrajectoryError` naming what is wrong: no points, unknown
  or foreign joint, duplicated joint, wrong number of positions, non-finite value, times not
  strictly increasing); a refused goal leaves the current motion untouched;
- positions beyond the joint limits of the robot description are clamped, and reported;
- execution interpolates linearly from the state at the goal's start (so a new goal replaces the
  old one smoothly), and each joint's velocity is saturated at its limit; a segment that would
  need a faster motion is reported and executed late (the joint catches up at its maximum speed);
- joints of the group that the goal leaves out hold their position.

Example::

    head = JointGroupSim(model, model.joints_of_group("head_"))
    report = head.set_goal(t_s=0.0, joint_names=["head_1_joint"], points=[(1.0, [2.0])])
    report.warnings   # ['head_1_joint: 2.000 clamped to its upper limit 1.309']
    head.step(0.5, 0.02); head.positions
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from spring_common.robot_model import RobotModel


class TrajectoryError(ValueError):
    """A trajectory goal that cannot be executed (the text says why)."""


class StaleTrajectory(TrajectoryError):
    """A trajectory stamped before the one being executed: it arrived late and is dropped."""


@dataclass(frozen=True)
class GoalReport:
    """What happened to an accepted goal: clamped positions, too-fast segments."""

    warnings: tuple[str, ...] = ()
    duration_s: float = 0.0


@dataclass
class _Goal:
    start_s: float
    times: np.ndarray           # (K+1,) from 0: the state at start, then the waypoints
    positions: np.ndarray       # (K+1, J) for the group's joints
    end_s: float = field(init=False)

    def __post_init__(self) -> None:
        self.end_s = self.start_s + float(self.times[-1])

    def reference(self, t_s: float) -> np.ndarray:
        tau = min(max(t_s - self.start_s, 0.0), float(self.times[-1]))
        return np.array([np.interp(tau, self.times, self.positions[:, j])
                         for j in range(self.positions.shape[1])])


class JointGroupSim:
    """The joints of one controller; see the module docstring."""

    def __init__(self, model: RobotModel, joint_names: Sequence[str],
                 initial: Mapping[str, float] | None = None, goal_tolerance_rad: float = 1e-3
                 ) -> None:
        if not joint_names:
            raise ValueError("a joint group needs at least one joint")
        self.joint_names = list(joint_names)
        joints = [model.joint(n) for n in self.joint_names]
        self.lower = np.array([j.lower for j in joints])
        self.upper = np.array([j.upper for j in joints])
        self.max_velocity = np.array([j.max_velocity for j in joints])
        initial = initial or {}
        self.positions = np.clip([float(initial.get(n, 0.0)) for n in self.joint_names],
                                 self.lower, self.upper)
        self.velocities = np.zeros(len(self.joint_names))
        self.tolerance = goal_tolerance_rad
        self._goal: _Goal | None = None
        self._goal_stamp_s = -math.inf  # header stamp of the goal being executed
        self._index = {n: i for i, n in enumerate(self.joint_names)}

    # -- goals ---------------------------------------------------------------------------------
    def set_goal(self, t_s: float, joint_names: Sequence[str],
                 points: Sequence[tuple[float, Sequence[float]]], start_s: float | None = None
                 ) -> GoalReport:
        """Validates and starts a trajectory; ``points`` are (time_from_start_s, positions).

        ``start_s`` is when time_from_start 0 is (the message's header stamp; now when None or
        in the past). Raises TrajectoryError without changing the current motion, and
        StaleTrajectory for a ``start_s`` older than that of the goal being executed: two nodes'
        commands travel on separate connections, so one sent before a hand-over may arrive
        after the new owner's (the newer command wins, as the stamps say).
        """
        if (start_s is not None and self._goal is not None
                and start_s < self._goal_stamp_s - 1e-9):
            raise StaleTrajectory(f"stamped {start_s:.3f} s, before the trajectory being "
                                  f"executed ({self._goal_stamp_s:.3f} s): arrived late, dropped")
        names = list(joint_names)
        if not names:
            raise TrajectoryError("trajectory names no joints")
        if not points:
            raise TrajectoryError("trajectory has no points")
        for name in names:
            if name not in self._index:
                raise TrajectoryError(
                    f"unknown joint '{name}' for this controller; its joints: "
                    f"{', '.join(self.joint_names)}")
        if len(set(names)) != len(names):
            raise TrajectoryError(f"joint names repeat: {names}")
        times, rows = [], []
        for k, (time_s, positions) in enumerate(points):
            if len(positions) != len(names):
                raise TrajectoryError(f"point {k} has {len(positions)} positions for "
                                      f"{len(names)} joints")
            values = np.asarray(positions, dtype=float)
            if not (math.isfinite(time_s) and np.all(np.isfinite(values))):
                raise TrajectoryError(f"point {k} has a non-finite time or position")
            if time_s < 0 or (times and time_s <= times[-1]):
                raise TrajectoryError(
                    f"point {k}: time_from_start {time_s:.3f} s must be >= 0 and later than "
                    f"the previous point's" + (f" ({times[-1]:.3f} s)" if times else ""))
            times.append(float(time_s))
            rows.append(values)
        start = t_s if start_s is None or start_s < t_s else start_s
        warnings: list[str] = []
        cols = [self._index[n] for n in names]
        table = np.tile(self.positions, (len(rows) + 1, 1))
        for k, values in enumerate(rows):
            table[k + 1, cols] = values
        for j in cols:
            name = self.joint_names[j]
            lo, hi = self.lower[j], self.upper[j]
            worst = table[1:, j][np.argmax(np.abs(np.clip(table[1:, j], lo, hi) - table[1:, j]))]
            if worst > hi + 1e-9:
                warnings.append(f"{name}: {worst:.3f} clamped to its upper limit {hi:.3f}")
            elif worst < lo - 1e-9:
                warnings.append(f"{name}: {worst:.3f} clamped to its lower limit {lo:.3f}")
        table = np.clip(table, self.lower, self.upper)
        # times from now: the current state now, held until the goal's start if it is later
        delay = start - t_s
        head = [0.0, delay] if delay > 0 else [0.0]
        all_times = np.concatenate([head, delay + np.asarray(times)])
        if delay > 0:
            table = np.vstack([table[:1], table])
        first = 2 if delay > 0 else 1
        if all_times[first] <= all_times[first - 1]:
            all_times[first] = all_times[first - 1] + 1e-6  # a first point at 0: asap
        speeds = np.abs(np.diff(table, axis=0)) / np.diff(all_times)[:, None]
        too_fast = speeds > self.max_velocity * (1 + 1e-6)
        for j in np.flatnonzero(too_fast.any(axis=0)):
            warnings.append(
                f"{self.joint_names[j]}: needs {speeds[:, j].max():.2f} rad/s, above its limit "
                f"{self.max_velocity[j]:.2f} rad/s; executed at the limit (late)")
        self._goal = _Goal(t_s, all_times, table)
        self._goal_stamp_s = -math.inf if start_s is None else start_s
        return GoalReport(tuple(warnings), float(all_times[-1]))

    def cancel(self) -> None:
        """Holds the current position."""
        self._goal = None

    @property
    def active(self) -> bool:
        """Whether a goal is still being executed."""
        return self._goal is not None

    def step(self, t_s: float, dt_s: float) -> bool:
        """Moves towards the reference at ``t_s`` within velocity limits; True when a goal ends."""
        if self._goal is None or dt_s <= 0:
            self.velocities = np.zeros_like(self.positions)
            return False
        reference = self._goal.reference(t_s)
        max_step = self.max_velocity * dt_s
        delta = np.clip(reference - self.positions, -max_step, max_step)
        self.positions = np.clip(self.positions + delta, self.lower, self.upper)
        self.velocities = delta / dt_s
        if t_s >= self._goal.end_s and np.all(np.abs(reference - self.positions)
                                              <= self.tolerance):
            self.positions = reference
            self._goal = None
            return True
        return False

    def position(self, name: str) -> float:
        return float(self.positions[self._index[name]])

    def state(self) -> dict[str, float]:
        return {n: float(p) for n, p in zip(self.joint_names, self.positions, strict=True)}
