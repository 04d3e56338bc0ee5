"""The gesture server's goal lifecycle, ROS-free: which goal plays, which parts it claims, how
it ends.

The ROS adapter (``ros_server.py``) turns each goal of ``/behaviour/gesture`` or ``/play_motion``
into a :class:`Goal`, and calls, under its own lock:

- :meth:`Scheduler.submit` when a goal arrives, :meth:`Scheduler.cancel` when one is cancelled:
  they answer the goals that end at once (refused, superseded, cancelled before they started) and
  flag the playing one (preempted, interrupted, cancelled);
- :meth:`Scheduler.start_next` in its worker, then :func:`check_request` and, once the motion is
  known, :func:`claimed_parts`; then a :class:`GestureTask` per played goal, ticked at the control
  rate with the time and the measured joints, until it returns an :class:`Outcome`.

Rules:

- at most one goal plays (``active``) and one waits (``pending``); ``busy_policy`` ``preempt``:
  a new goal replaces the waiting one and preempts the playing one; ``reject``: a new goal while
  one plays or waits is CONTROLLER_BUSY;
- an *idle* motion (its name matches ``idle_pattern``, ``alive_*``) gives way at once to a
  requested (non-idle) gesture under either policy: it is cancelled with the message
  "interrupted: 'wave' was requested; idle motions (alive_*) give way to requested gestures";
- a played goal ends SUCCEEDED when the joints reach the goal; preempted or interrupted
  (cancelled, OTHER_ERROR; the next goal plans from where the joints are); cancelled (the arms
  go to the rest motion); timed out (GOAL_NOT_REACHED, the joints hold); GOAL_NOT_REACHED when
  the joints do not follow; OTHER_ERROR when ``/joint_states`` is missing or stale;
- a controller whose joints have not started to move when the plan has moved them
  ``takeup_rad`` is sent the motion again (once per goal), from where the joints are: a
  trajectory on a command topic is fire-and-forget, and one lost on its way looks so.

Example::

    scheduler = Scheduler("reject", "alive_*")
    scheduler.submit(Goal("1", Request("alive_1")))      # [] : queued
    scheduler.start_next()                               # Goal 1 plays
    scheduler.submit(Goal("2", Request("wave")))         # [] : goal 1 is flagged interrupted
    task = GestureTask(goal, plan, TrackingTolerances(), started_s=now, sent_s=now)
    tick = task.tick(now, actual)                        # tick.progress, tick.outcome
"""

from __future__ import annotations

import enum
import fnmatch
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from gesture_generation.planning import (
    Plan,
    State,
    Tracker,
    TrackingTolerances,
    not_taken_up,
)

TARGET_NONE, TARGET_PERSON, TARGET_POINT = 0, 1, 2  # spring_nvb_msgs/GestureGoal TARGET_*
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
_PERSON_ID = re.compile(r"[A-Za-z][A-Za-z0-9_]*")  # ROS4HRI ids, as PeopleListener accepts them
PART_ORDER = ("head", "eyes", "arm_left", "arm_right")


class Code(enum.IntEnum):
    """spring_nvb_msgs/GestureResult error codes (PlayMotion has no INVALID_GOAL: OTHER_ERROR)."""

    SUCCEEDED = 1
    MOTION_NOT_FOUND = -1
    INVALID_GOAL = -2
    CONTROLLER_BUSY = -3
    TRAJECTORY_ERROR = -5
    GOAL_NOT_REACHED = -6
    OTHER_ERROR = -42


class End(enum.Enum):
    """How the action goal ends (actionlib): succeeded, cancelled (state PREEMPTED), aborted."""

    SUCCEEDED = "succeeded"
    CANCELLED = "cancelled"
    ABORTED = "aborted"


class Stop(enum.Enum):
    """What the adapter does with the joints when a goal ends."""

    NONE = "none"  # leave them (success, or the next goal plans from where they are)
    HOLD = "hold"  # stop them where they are
    REST = "rest"  # play the rest motion (cancel)


class GoalFailure(Exception):
    """A goal that cannot be played: its result code and a readable reason."""

    def __init__(self, code: Code, message: str) -> None:
        super().__init__(message)
        self.code = code
        self.message = message


@dataclass(frozen=True)
class Outcome:
    """How a goal ended: the action's end, the result's code and message, duration (s)."""

    end: End
    code: Code
    message: str
    duration_s: float = 0.0
    stop: Stop = Stop.NONE


@dataclass(frozen=True)
class Request:
    """A goal of either action, in one form (``point`` in ``frame_id``, m; ``timeout_s`` s)."""

    name: str
    target_type: int = TARGET_NONE
    target_id: str = ""
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    frame_id: str = ""
    timeout_s: float = 0.0

    @property
    def has_target(self) -> bool:
        return self.target_type != TARGET_NONE


def check_request(request: Request) -> None:
    """Raise :class:`GoalFailure` for a malformed goal; return for a well-formed one.

    A name that cannot be a motion is MOTION_NOT_FOUND (as play_motion answers); a non-finite or
    negative timeout, a bad target type, a malformed person id, a non-finite point or a point
    without a frame are INVALID_GOAL. Whether the motion or the person exists is checked later.
    """
    if not _NAME.fullmatch(request.name or ""):
        raise GoalFailure(
            Code.MOTION_NOT_FOUND, f"'{request.name}' is not a motion name (letters, digits, _)"
        )
    if not (math.isfinite(request.timeout_s) and request.timeout_s >= 0.0):
        raise GoalFailure(
            Code.INVALID_GOAL,
            f"timeout {request.timeout_s} s: must be a finite number >= 0 (0 = no timeout)",
        )
    if request.target_type == TARGET_PERSON:
        if not _PERSON_ID.fullmatch(request.target_id or ""):
            raise GoalFailure(
                Code.INVALID_GOAL,
                f"invalid person id '{request.target_id}': a ROS4HRI id is a letter, then "
                "letters, digits or _",
            )
    elif request.target_type == TARGET_POINT:
        if not all(math.isfinite(v) for v in request.point):
            raise GoalFailure(
                Code.INVALID_GOAL, f"target point {list(request.point)} is not finite"
            )
        if not request.frame_id:
            raise GoalFailure(Code.INVALID_GOAL, "target point has no header.frame_id")
    elif request.target_type != TARGET_NONE:
        raise GoalFailure(
            Code.INVALID_GOAL,
            f"target_type {request.target_type} is not one of "
            "TARGET_NONE=0, TARGET_PERSON=1, TARGET_POINT=2",
        )


def is_idle(name: str, idle_pattern: str) -> bool:
    """Whether ``name`` is an idle motion (``fnmatch`` pattern, e.g. ``alive_*``)."""
    return fnmatch.fnmatchcase(name, idle_pattern)


def claimed_parts(
    joints: Sequence[str],
    groups: Mapping[str, Sequence[str]],
    controller_parts: Mapping[str, str],
    has_target: bool,
) -> tuple[str, ...]:
    """The robot parts (``/robot/ownership``) a motion commands while it plays.

    Each joint's controller (``groups``: controller -> its joints) gives a part
    (``controller_parts``: ``head_controller`` -> ``head``); a goal with a target also commands
    the ``eyes`` (it sends the target to ``/robot_face/look_at``). Joints of no controller claim
    nothing (the motion is refused with TRAJECTORY_ERROR before it plays).

    >>> claimed_parts(["head_1_joint"], {"head_controller": ["head_1_joint"]},
    ...               {"head_controller": "head"}, has_target=True)
    ('head', 'eyes')
    """
    parts = {
        controller_parts[c]
        for c, members in groups.items()
        if c in controller_parts and any(j in members for j in joints)
    }
    if has_target:
        parts.add("eyes")
    return tuple(sorted(parts, key=lambda p: (PART_ORDER + (p,)).index(p)))


def activity(request: Request) -> str:
    """The claim's activity text, e.g. ``gesture 'nod'``."""
    return f"gesture '{request.name}'"


class Goal:
    """One accepted goal: its id, the action it came on, its request, and what was asked of it.

    ``token`` is the adapter's (the actionlib goal handle). The flags are set by the
    :class:`Scheduler` and read by the :class:`GestureTask` that plays the goal.
    """

    def __init__(self, goal_id: str, request: Request, kind: str = "gesture", token: Any = None):
        self.id = goal_id
        self.request = request
        self.kind = kind
        self.token = token
        self.cancel = False
        self.preempted_by: str | None = None
        self.interrupted: str | None = None  # the reason an idle motion gave way

    @property
    def name(self) -> str:
        return self.request.name


def interruption(goal: Goal, elapsed_s: float) -> Outcome | None:
    """The outcome a preempted, interrupted or cancelled goal ends with now, else None."""
    if goal.interrupted is not None:
        return Outcome(End.CANCELLED, Code.OTHER_ERROR, goal.interrupted, elapsed_s)
    if goal.preempted_by is not None:
        return Outcome(
            End.CANCELLED,
            Code.OTHER_ERROR,
            f"preempted by '{goal.preempted_by}' after {elapsed_s:.2f} s",
            elapsed_s,
        )
    if goal.cancel:
        return Outcome(End.CANCELLED, Code.OTHER_ERROR, "cancelled", elapsed_s, Stop.REST)
    return None


class Scheduler:
    """Which goal plays and which waits; see the module text for the rules. Not thread-safe:
    the adapter calls it under its lock."""

    def __init__(self, busy_policy: str, idle_pattern: str) -> None:
        if busy_policy not in ("preempt", "reject"):
            raise ValueError(f"busy_policy={busy_policy!r}: allowed values are preempt, reject")
        self.busy_policy = busy_policy
        self.idle_pattern = idle_pattern
        self.active: Goal | None = None
        self.pending: Goal | None = None

    def idle(self, goal: Goal) -> bool:
        return is_idle(goal.name, self.idle_pattern)

    def _gives_way(self, goal: Goal, new: Goal) -> bool:
        return self.idle(goal) and not self.idle(new)

    def submit(self, new: Goal) -> list[tuple[Goal, Outcome]]:
        """Queue ``new``; returns the goals that end now with their outcomes."""
        busy = [g for g in (self.active, self.pending) if g is not None]
        if busy and self.busy_policy == "reject" and not all(self._gives_way(g, new) for g in busy):
            playing = (self.pending or self.active).name
            return [
                (
                    new,
                    Outcome(
                        End.ABORTED,
                        Code.CONTROLLER_BUSY,
                        f"busy playing '{playing}' (busy_policy: reject)",
                    ),
                )
            ]
        reason = (
            f"interrupted: '{new.name}' was requested; idle motions ({self.idle_pattern}) give "
            "way to requested gestures"
        )
        ended = []
        if self.pending is not None:
            message = (
                reason
                if self._gives_way(self.pending, new)
                else f"superseded by '{new.name}' before it started"
            )
            ended.append((self.pending, Outcome(End.CANCELLED, Code.OTHER_ERROR, message)))
        if self.active is not None:
            if self._gives_way(self.active, new):
                self.active.interrupted = reason
            else:
                self.active.preempted_by = new.name
        self.pending = new
        return ended

    def cancel(self, goal_id: str) -> list[tuple[Goal, Outcome]]:
        """Cancel goal ``goal_id``: a waiting one ends now (returned), a playing one is flagged."""
        if self.pending is not None and self.pending.id == goal_id:
            goal, self.pending = self.pending, None
            return [(goal, Outcome(End.CANCELLED, Code.OTHER_ERROR, "cancelled before it started"))]
        if self.active is not None and self.active.id == goal_id:
            self.active.cancel = True
        return []

    def start_next(self) -> Goal | None:
        """The waiting goal, now playing (None when none waits)."""
        if self.pending is None:
            return None
        self.active, self.pending = self.pending, None
        return self.active

    def finished(self, goal: Goal) -> None:
        if self.active is goal:
            self.active = None


@dataclass(frozen=True)
class Tick:
    """One control tick: the feedback progress (0..1, None before any), the outcome if over, and
    the controllers whose trajectory did not take (``resend``: send the plan again, once)."""

    progress: float | None = None
    outcome: Outcome | None = None
    resend: tuple[str, ...] = ()


class GestureTask:
    """One goal whose trajectory was sent at ``sent_s``; ticked with the measured joints.

    ``actual``: the plan's joints now (rad, in ``plan.joints`` order), or None with ``problem``
    saying why they are not known (missing or stale ``/joint_states``). ``columns``: the plan's
    columns per controller; with them, a controller whose joints have not started to move
    when the plan has moved them ``tolerances.takeup_rad`` is named once in ``Tick.resend``
    (the adapter sends the motion again from where the joints are and calls `restart`).
    """

    def __init__(
        self,
        goal: Goal,
        plan: Plan,
        tolerances: TrackingTolerances,
        started_s: float,
        sent_s: float,
        columns: Mapping[str, Sequence[int]] | None = None,
    ) -> None:
        self.goal = goal
        self.started_s = started_s
        self.tolerances = tolerances
        self.columns = dict(columns or {})
        self.resent = False
        self.restart(plan, sent_s)

    def restart(self, plan: Plan, sent_s: float) -> None:
        """Track ``plan``, sent at ``sent_s`` (the same joints, sent again)."""
        self.plan = plan
        self.sent_s = sent_s
        self.tracker = Tracker(plan, self.tolerances)

    def tick(self, now_s: float, actual: np.ndarray | None, problem: str = "") -> Tick:
        elapsed = now_s - self.sent_s
        ended = interruption(self.goal, elapsed)
        if ended is not None:
            return Tick(outcome=ended)
        timeout_s = self.goal.request.timeout_s
        if timeout_s > 0 and elapsed > timeout_s:
            return Tick(
                outcome=Outcome(
                    End.ABORTED,
                    Code.GOAL_NOT_REACHED,
                    f"timed out after {timeout_s:.2f} s of {self.plan.duration_s:.2f} s; the "
                    "joints stopped where they were",
                    elapsed,
                    Stop.HOLD,
                )
            )
        if actual is None:
            return Tick(outcome=Outcome(End.ABORTED, Code.OTHER_ERROR, problem, elapsed, Stop.HOLD))
        if not self.resent:
            silent = not_taken_up(
                self.plan, self.columns, elapsed, actual, self.tolerances.takeup_rad
            )
            if silent:
                self.resent = True
                return Tick(resend=tuple(silent))
        status = self.tracker.update(elapsed, np.asarray(actual, dtype=float))
        if status.state is State.SUCCEEDED:
            return Tick(
                status.progress,
                Outcome(
                    End.SUCCEEDED,
                    Code.SUCCEEDED,
                    f"'{self.plan.name}' played in {elapsed:.2f} s",
                    now_s - self.started_s,
                ),
            )
        if status.state in (State.PATH_ERROR, State.GOAL_NOT_REACHED):
            return Tick(
                status.progress,
                Outcome(End.ABORTED, Code.GOAL_NOT_REACHED, status.message, elapsed, Stop.HOLD),
            )
        return Tick(status.progress)


def check_controllers(
    joints: Sequence[str], groups: Mapping[str, Sequence[str]], name: str
) -> None:
    """TRAJECTORY_ERROR (GoalFailure) if one of ``joints`` is driven by none of the controllers."""
    for joint in joints:
        if not any(joint in members for members in groups.values()):
            raise GoalFailure(
                Code.TRAJECTORY_ERROR,
                f"motion '{name}': joint '{joint}' is driven by none of the controllers "
                f"{', '.join(sorted(groups))}",
            )
