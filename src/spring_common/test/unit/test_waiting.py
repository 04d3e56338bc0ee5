"""wait_on: woken by the update it waits for; at the deadline, None or the last reason."""

from __future__ import annotations

import threading
import time

import pytest
from spring_common.waiting import wait_on


class Store:
    """A value that a callback sets, as a node's core stores its latest message."""

    def __init__(self) -> None:
        self.cond = threading.Condition()
        self.value: str | None = None

    def set(self, value: str) -> None:
        with self.cond:
            self.value = value
            self.cond.notify_all()

    def get_or_raise(self) -> str:
        if self.value is None:
            raise LookupError("nothing yet")
        return self.value


def test_the_update_wakes_the_wait() -> None:
    store = Store()
    feeder = threading.Timer(0.2, store.set, ("first",))
    feeder.start()
    started = time.monotonic()
    assert wait_on(store.cond, lambda: store.value, time.monotonic, wait_s=5.0) == "first"
    assert 0.15 <= time.monotonic() - started < 2.0  # woken by the update, not the deadline
    feeder.join()


def test_a_value_already_there_is_given_without_waiting() -> None:
    store = Store()
    store.set("there")
    assert wait_on(store.cond, lambda: store.value, lambda: 0.0, wait_s=0.0) == "there"


def test_the_deadline_gives_none_or_the_last_reason() -> None:
    store = Store()
    clock = iter([10.0, 10.3, 10.6]).__next__  # deadline 10.5: one wait, then over
    assert wait_on(store.cond, lambda: store.value, clock, wait_s=0.5, poll_s=0.01) is None
    clock = iter([10.0, 10.3, 10.6]).__next__
    with pytest.raises(LookupError, match="nothing yet"):
        wait_on(store.cond, store.get_or_raise, clock, wait_s=0.5, retry_on=(LookupError,),
                poll_s=0.01)


def test_other_exceptions_are_not_retried() -> None:
    def broken() -> str:
        raise ValueError("a bug, not a missing state")

    with pytest.raises(ValueError, match="a bug"):
        wait_on(threading.Condition(), broken, iter([0.0]).__next__, wait_s=5.0)
