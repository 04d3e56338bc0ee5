"""The latest measured position of each joint, with its age (ROS-free; the adapter feeds it).

Example::

    joints = JointPositions()
    joints.update(["head_1_joint"], [0.1], now_s=12.0)
    joints.get(["head_1_joint"], now_s=12.2, max_age_s=0.5)   # {"head_1_joint": 0.1}

`wait` is `get` that gives the joints up to ``wait_s`` to appear or become fresh: a goal that
comes before a starting robot's first ``/joint_states`` (seen: the first goal of a rostest,
sent as the server connected to the fake ARI) is played, not refused.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Sequence

from spring_common.waiting import wait_on

from gesture_generation.lifecycle import Code, GoalFailure


class JointPositions:
    """Latest position of every joint seen on ``/joint_states``, with its receive time (s)."""

    def __init__(self) -> None:
        self._lock = threading.Condition(threading.RLock())  # update() wakes a wait()
        self._positions: dict[str, float] = {}
        self._stamps: dict[str, float] = {}

    def update(self, names: Sequence[str], positions: Sequence[float], now_s: float) -> bool:
        """Store a message's finite positions; False (nothing stored) when the lengths differ."""
        if len(positions) != len(names):
            return False
        with self._lock:
            for name, position in zip(names, positions, strict=True):
                if math.isfinite(position):
                    self._positions[name] = float(position)
                    self._stamps[name] = now_s
            self._lock.notify_all()
        return True

    def get(self, joints: Sequence[str], now_s: float, max_age_s: float) -> dict[str, float]:
        """Positions of ``joints``; GoalFailure OTHER_ERROR when one is missing or stale."""
        with self._lock:
            missing = [j for j in joints if j not in self._positions]
            stale = [j for j in joints if j in self._stamps and now_s - self._stamps[j] > max_age_s]
            if missing or stale:
                what = (
                    f"no position of {', '.join(missing)}"
                    if missing
                    else f"{', '.join(stale)} not updated for more than {max_age_s} s"
                )
                raise GoalFailure(Code.OTHER_ERROR, f"/joint_states: {what}; is the robot running?")
            return {j: self._positions[j] for j in joints}

    def wait(self, joints: Sequence[str], clock: Callable[[], float], max_age_s: float,
             wait_s: float) -> dict[str, float]:
        """`get` at ``clock()`` (s), retried as messages come for up to ``wait_s``; then the
        last GoalFailure."""
        return wait_on(self._lock, lambda: self.get(joints, clock(), max_age_s), clock, wait_s,
                       retry_on=(GoalFailure,))
