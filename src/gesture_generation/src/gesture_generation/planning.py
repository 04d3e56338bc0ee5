"""From a motion and the robot's current joint state to a timed trajectory, and its tracking.

``plan_motion`` prepends the current state and a smooth approach (as play_motion does: a first
point at ``time_from_start: 0`` gets an approach time from the distance and an approach speed),
fills in waypoint velocities (PAL's rule: zero at the ends and where a joint turns, the mean of the
neighbouring slopes elsewhere) and samples the result as the cubic Hermite spline that a joint
trajectory controller plays. ``Tracker`` compares ``joint_states`` with it: progress along the
trajectory, path deviation, and whether the goal was reached.

Example::

    plan = plan_motion(motion, {"head_1_joint": 0.0, "head_2_joint": 0.0}, model)
    tracker = Tracker(plan, TrackingTolerances())
    status = tracker.update(elapsed_s=1.0, actual=np.array([...]))   # status.state, .progress
"""

from __future__ import annotations

import enum
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from spring_common.robot_model import RobotModel

from gesture_generation.motions import Motion, MotionError


@dataclass(frozen=True)
class Plan:
    """A trajectory from the current state: ``positions[k]`` at ``times[k]`` (``times[0] == 0``)."""

    name: str
    joints: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    approach_s: float

    @property
    def duration_s(self) -> float:
        return float(self.times[-1])

    @property
    def goal(self) -> np.ndarray:
        return self.positions[-1]

    def sample(self, t: float) -> np.ndarray:
        """Positions at ``t`` seconds (clamped to the trajectory), cubic Hermite between points."""
        if t <= 0.0:
            return self.positions[0].copy()
        if t >= self.duration_s:
            return self.positions[-1].copy()
        k = int(np.searchsorted(self.times, t, side="right")) - 1
        t0, t1 = self.times[k], self.times[k + 1]
        h = t1 - t0
        s = (t - t0) / h
        h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
        h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
        return (
            h00 * self.positions[k]
            + h10 * h * self.velocities[k]
            + h01 * self.positions[k + 1]
            + h11 * h * self.velocities[k + 1]
        )

    def split(self, groups: Mapping[str, Sequence[str]]) -> dict[str, list[int]]:
        """Column indices of the plan's joints per group (controller); joints of no group raise."""
        out: dict[str, list[int]] = {}
        for j, joint in enumerate(self.joints):
            owner = next((g for g, members in groups.items() if joint in members), None)
            if owner is None:
                raise MotionError(
                    f"motion '{self.name}': joint '{joint}' is driven by none of the controllers "
                    f"{', '.join(sorted(groups))}"
                )
            out.setdefault(owner, []).append(j)
        return out


def waypoint_velocities(times: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """Velocities at the waypoints: 0 at both ends and at turning points, else the mean slope."""
    vel = np.zeros_like(positions)
    for k in range(1, len(times) - 1):
        before = (positions[k] - positions[k - 1]) / (times[k] - times[k - 1])
        after = (positions[k + 1] - positions[k]) / (times[k + 1] - times[k])
        monotone = np.sign(before) * np.sign(after) > 0
        vel[k] = np.where(monotone, 0.5 * (before + after), 0.0)
    return vel


def approach_time(
    model: RobotModel,
    joints: Sequence[str],
    start: np.ndarray,
    first: np.ndarray,
    speed_radps: float,
    min_s: float,
) -> float:
    """Time from ``start`` to ``first`` at ``speed_radps`` (capped at each joint's limit)."""
    vmax = np.array([min(speed_radps, model.joint(j).max_velocity) for j in joints])
    return max(min_s, float(np.max(np.abs(first - start) / vmax)))


def plan_motion(
    motion: Motion,
    current: Mapping[str, float],
    model: RobotModel,
    approach_speed_radps: float = 0.5,
    approach_min_s: float = 0.5,
) -> Plan:
    """The motion as played from ``current`` (joint name -> rad).

    A first point at time 0 is reached after an approach computed from the distance at
    ``approach_speed_radps``; a later first point keeps its time unless the joints' velocity
    limits need longer. The rest of the motion keeps its timing, shifted by the difference.
    """
    missing = [j for j in motion.joints if j not in current]
    if missing:
        raise MotionError(
            f"motion '{motion.name}': no current position for {', '.join(missing)} in joint_states"
        )
    start = np.array([current[j] for j in motion.joints], dtype=float)
    first = motion.positions[0]
    t0 = float(motion.times[0])
    if t0 == 0.0:
        approach = approach_time(
            model, motion.joints, start, first, approach_speed_radps, approach_min_s
        )
    else:
        fastest = approach_time(model, motion.joints, start, first, np.inf, 0.0)
        approach = max(t0, fastest)
    times = np.concatenate([[0.0], motion.times + (approach - t0)])
    positions = np.vstack([start, motion.positions])
    if motion.velocities is not None:
        velocities = np.vstack([np.zeros_like(start), motion.velocities])
        velocities[-1] = 0.0
    else:
        velocities = waypoint_velocities(times, positions)
    return Plan(motion.name, motion.joints, times, positions, velocities, approach)


def pose_motion(name: str, pose: Mapping[str, float]) -> Motion:
    """A one-point motion to ``pose`` (reached after the planned approach)."""
    joints = tuple(pose)
    return Motion(name, joints, np.array([0.0]), np.array([[pose[j] for j in joints]], dtype=float))


class State(enum.Enum):
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    PATH_ERROR = "path_error"
    GOAL_NOT_REACHED = "goal_not_reached"


@dataclass(frozen=True)
class TrackingTolerances:
    """How closely ``joint_states`` must follow (rad, s); ``path_rad`` 0 disables the path check."""

    goal_rad: float = 0.05
    path_rad: float = 0.6
    goal_time_s: float = 1.5
    progress_step_s: float = 0.05
    takeup_rad: float = 0.05

    def __post_init__(self) -> None:
        for name in ("goal_rad", "goal_time_s", "progress_step_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"tolerance {name}={getattr(self, name)} must be > 0")
        for name in ("path_rad", "takeup_rad"):
            value = getattr(self, name)
            if not value >= 0:
                raise ValueError(f"tolerance {name}={value} must be >= 0 (0 disables)")


@dataclass(frozen=True)
class Status:
    state: State
    progress: float
    message: str = ""


def not_taken_up(
    plan: Plan,
    columns: Mapping[str, Sequence[int]],
    elapsed_s: float,
    actual: np.ndarray,
    takeup_rad: float,
) -> list[str]:
    """The controllers (keys of ``columns``, the plan's columns of each) whose joints have not
    started to move (less than a tenth of ``takeup_rad`` from the plan's start) although by
    ``elapsed_s`` the plan has moved one of them ``takeup_rad`` or more: a trajectory sent on a
    topic is fire-and-forget, and one that never reached its controller shows only so."""
    if takeup_rad <= 0:
        return []
    planned = np.abs(plan.sample(elapsed_s) - plan.positions[0])
    moved = np.abs(np.asarray(actual, dtype=float) - plan.positions[0])
    return [
        controller
        for controller, cols in columns.items()
        if len(cols) and planned[cols].max() >= takeup_rad and moved[cols].max() < takeup_rad / 10
    ]


class Tracker:
    """Follows a plan's execution from joint states.

    Progress is how far along the trajectory the measured joints are: the time ``tau`` (never
    decreasing, never ahead of the clock) whose planned positions are nearest to the measurement,
    over the duration.
    """

    def __init__(self, plan: Plan, tolerances: TrackingTolerances) -> None:
        self.plan = plan
        self.tol = tolerances
        self._tau = 0.0

    def update(self, elapsed_s: float, actual: np.ndarray) -> Status:
        plan, tol = self.plan, self.tol
        now = min(elapsed_s, plan.duration_s)
        grid = np.arange(self._tau, now + 1e-9, tol.progress_step_s)
        if len(grid) == 0 or grid[-1] < now:
            grid = np.append(grid, now)
        errors = np.array([float(np.max(np.abs(plan.sample(t) - actual))) for t in grid])
        # the latest of the near-best matches: a motion that repeats itself (a wave) has several
        close = np.flatnonzero(errors <= errors.min() + 0.5 * tol.goal_rad)
        self._tau = float(grid[close[-1]])
        progress = self._tau / plan.duration_s if plan.duration_s > 0 else 1.0
        deviation = np.abs(plan.sample(now) - actual)
        worst = int(np.argmax(deviation))
        if tol.path_rad > 0 and elapsed_s < plan.duration_s and deviation[worst] > tol.path_rad:
            return Status(
                State.PATH_ERROR,
                progress,
                f"joint '{plan.joints[worst]}' is {deviation[worst]:.3f} rad off the "
                f"trajectory at t={elapsed_s:.2f} s (path tolerance {tol.path_rad} rad)",
            )
        if elapsed_s < plan.duration_s:
            return Status(State.RUNNING, min(progress, 0.99))
        goal_error = np.abs(plan.goal - actual)
        worst = int(np.argmax(goal_error))
        if goal_error[worst] <= tol.goal_rad:
            return Status(State.SUCCEEDED, 1.0)
        if elapsed_s > plan.duration_s + tol.goal_time_s:
            return Status(
                State.GOAL_NOT_REACHED,
                progress,
                f"joint '{plan.joints[worst]}' ended {goal_error[worst]:.3f} rad from its "
                f"goal {plan.goal[worst]:.3f} rad, {tol.goal_time_s} s after the "
                f"trajectory's end (goal tolerance {tol.goal_rad} rad)",
            )
        return Status(State.RUNNING, min(progress, 0.99))
