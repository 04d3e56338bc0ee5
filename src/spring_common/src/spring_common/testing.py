"""Helpers for the workspace's tests: waiting on conditions instead of sleeping."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")


class ConditionTimeout(AssertionError):
    """A condition a test waited for did not come true in time."""


def wait_for(
    condition: Callable[[], T], timeout_s: float, what: str, period_s: float = 0.02
) -> T:
    """Polls ``condition`` until it returns a truthy value, which is returned.

    Raises ConditionTimeout naming ``what`` (and the last exception the condition raised, if
    any) after ``timeout_s`` of wall time. Example::

        pose = wait_for(lambda: listener.person("p1"), 5.0, "person p1 tracked")
    """
    deadline = time.monotonic() + timeout_s
    last_error: Exception | None = None
    while True:
        try:
            value = condition()
            if value:
                return value
        except Exception as err:  # noqa: BLE001 - reported below if it never succeeds
            last_error = err
        if time.monotonic() > deadline:
            detail = f" (last error: {last_error!r})" if last_error else ""
            raise ConditionTimeout(f"timed out after {timeout_s} s waiting for {what}{detail}")
        time.sleep(period_s)
