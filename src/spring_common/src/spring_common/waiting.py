"""Waiting, in a node's core, for a state that a callback will bring (ROS-free).

A goal that comes before a starting robot's first message (``/joint_states``, say) should be
served once it arrives, not refused at once. The store notifies a condition on each update; the
goal's thread retries under that condition until the state is there or the wait is over.

Example::

    head = wait_on(cond, lambda: store.latest(clock(), 0.5), clock, wait_s=2.0)
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")


def wait_on(condition: threading.Condition, attempt: Callable[[], T | None],
            clock: Callable[[], float], wait_s: float,
            retry_on: tuple[type[Exception], ...] = (), poll_s: float = 0.1) -> T | None:
    """``attempt()`` under ``condition``, again each time it is notified, until it gives a value.

    "Not yet" is None or one of the ``retry_on`` exceptions. After ``wait_s`` by ``clock`` (s):
    None, or the last such exception raised again. The condition is also rechecked every
    ``poll_s`` of wall time, for a clock that is not wall time (simulated time).
    """
    deadline = clock() + wait_s
    with condition:
        while True:
            failure: Exception | None = None
            try:
                result = attempt()
            except retry_on as error:
                result, failure = None, error
            if result is not None:
                return result
            left = deadline - clock()
            if left <= 0:
                if failure is not None:
                    raise failure
                return None
            condition.wait(min(left, poll_s))
