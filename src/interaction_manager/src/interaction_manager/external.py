"""Goals of other clients on the behaviour servers, and the hold they put on the planner (ROS-free).

The person at the keyboard outranks the autonomous planner, as in a twist_mux lock: a goal that
another client (``rosrun ... navigate.py``, a script, a teammate's planner) sends to
``/behaviour/navigate``, ``look_at`` or ``gesture`` wins. The server preempts the manager's goal;
the manager sends none of its own to that server while the other client's goal runs, and its
plans start no new interaction while any such goal runs nor for ``hold_s`` after the last one
ended (the ``external_hold()`` guard function). The node feeds this class each server's goal
status list (``<server>/status``); goals are told apart by their id, which actionlib prefixes with
the sending node's name.

Example::

    hold = ExternalGoals(own_node="/interaction_manager", hold_s=30.0)
    hold.update("/behaviour/navigate", [("/navigate_1-1-17.2", ACTIVE)], now=17.3)
    hold.held(20.0)          # True: a rosrun goal is running
    hold.update("/behaviour/navigate", [], now=40.0)
    hold.remaining_s(55.0)   # 15.0: the hold lasts 30 s after the goal ended
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

# actionlib_msgs/GoalStatus codes of a goal that still runs (PENDING, ACTIVE, PREEMPTING,
# RECALLING); the others are terminal
RUNNING_STATUSES = frozenset({0, 1, 6, 7})


@dataclass
class ExternalGoals:
    """Which goals of other clients run on which server, and the hold they make."""

    own_node: str
    hold_s: float = 30.0
    active: dict[str, tuple[str, ...]] = field(default_factory=dict)  # server -> goal ids
    last_end_s: float = -math.inf
    _was_held: bool = False
    # nodes acting for this one: their goals count as its own (the co-speech server, whose
    # Gesture goals play the manager's ``say``)
    delegates: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not (math.isfinite(self.hold_s) and self.hold_s >= 0):
            raise ValueError(f"interaction_manager.external_hold_s: {self.hold_s!r} must be a "
                             "finite number >= 0 (s)")

    def is_own(self, goal_id: str) -> bool:
        """Whether this node, or a delegate, sent the goal (ids are "<node>-<n>-<stamp>")."""
        return any(goal_id.startswith(n + "-") for n in (self.own_node, *self.delegates))

    def update(self, server: str, statuses: Iterable[tuple[str, int]], now_s: float) -> list[str]:
        """A server's status list: (goal id, GoalStatus code) pairs. Returns the ids of other
        clients' goals seen running for the first time."""
        running = tuple(sorted(gid for gid, status in statuses
                               if status in RUNNING_STATUSES and not self.is_own(gid)))
        before = self.active.get(server, ())
        if set(before) - set(running):
            self.last_end_s = now_s
        if running:
            self.active[server] = running
        else:
            self.active.pop(server, None)
        return [gid for gid in running if gid not in before]

    def running(self, server: str | None = None) -> list[str]:
        """Other clients' goals running now, as "<server>: <goal id>" (on ``server`` if given)."""
        return [f"{s}: {gid}" for s, ids in sorted(self.active.items())
                if server in (None, s) for gid in ids]

    def remaining_s(self, now_s: float) -> float:
        """How long the hold lasts yet (s): ``hold_s`` after the last goal ended; inf while one
        runs; 0 when there is no hold."""
        if self.active:
            return math.inf
        return max(self.last_end_s + self.hold_s - now_s, 0.0)

    def held(self, now_s: float) -> bool:
        return self.remaining_s(now_s) > 0.0

    def reason(self, now_s: float) -> str:
        """Why the planner holds, readable ("" when it does not)."""
        if self.active:
            return (f"goals of other clients are running ({'; '.join(self.running())}): no new "
                    f"interaction until {self.hold_s:g} s after they end")
        left = self.remaining_s(now_s)
        if left > 0.0:
            return (f"a goal of another client ended {now_s - self.last_end_s:.0f} s ago: no new "
                    f"interaction for {left:.0f} s more")
        return ""

    def hold_ended(self, now_s: float) -> bool:
        """True once, at the first call after a hold is over (the planner then looks again at
        who wants to interact)."""
        held = self.held(now_s)
        ended, self._was_held = self._was_held and not held, held
        return ended

    def facts(self, now_s: float, autonomous: bool) -> dict[str, object]:
        """The ``autonomy`` fact of every plan's knowledge base."""
        left = self.remaining_s(now_s)
        return {"autonomous": autonomous, "held": left > 0.0,
                "remaining_s": left if math.isfinite(left) else -1.0,
                "reason": self.reason(now_s), "external_goals": self.running()}
