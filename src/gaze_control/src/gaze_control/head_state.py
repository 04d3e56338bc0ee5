"""The head's latest measured pan and tilt, with its receive time (ROS-free; the node feeds it).

`LatestHead.wait` gives a goal up to ``wait_s`` for a fresh state: a goal that comes before a
starting robot's first ``/joint_states`` is served, not failed at once.

Example::

    head = LatestHead()
    head.update(HeadAngles(0.1, -0.2), now_s=12.0)
    head.latest(now_s=12.3, max_age_s=0.5)   # HeadAngles(pan=0.1, tilt=-0.2)
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable

from spring_common.waiting import wait_on

from gaze_control.geometry import HeadAngles


class LatestHead:
    """Thread-safe: a callback stores, control loops read and wait."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._angles: HeadAngles | None = None
        self._stamp = -math.inf

    def update(self, angles: HeadAngles, now_s: float) -> None:
        with self._cond:
            self._angles, self._stamp = angles, now_s
            self._cond.notify_all()

    def latest(self, now_s: float, max_age_s: float) -> HeadAngles | None:
        """The angles, None if none arrived within ``max_age_s`` of ``now_s``."""
        with self._cond:
            if self._angles is None or now_s - self._stamp > max_age_s:
                return None
            return self._angles

    def age_s(self, now_s: float) -> float:
        with self._cond:
            return now_s - self._stamp

    def wait(self, clock: Callable[[], float], max_age_s: float, wait_s: float
             ) -> HeadAngles | None:
        """`latest` at ``clock()`` (s), retried as states come for up to ``wait_s``."""
        return wait_on(self._cond, lambda: self.latest(clock(), max_age_s), clock, wait_s)
