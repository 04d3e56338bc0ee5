"""The model behind the page: named JSON sections, each with a version, and a change signal.

Writers (the ROS adapter's callbacks and timers) replace whole sections; readers (HTTP handlers,
one thread per server-sent-events client) take a snapshot or wait for sections newer than the
versions they already sent. A section that is set to an equal value does not count as a change,
so a 10 Hz scene sampler pushes nothing while nothing moves.

Example:
    >>> state = MonitorState()
    >>> state.set("scene", {"robot": None})
    1
    >>> version, changed = state.wait_changes(0, timeout_s=0.0)
    >>> version, sorted(changed)
    (1, ['scene'])
"""

from __future__ import annotations

import copy
import threading
import time
import uuid
from typing import Any

#: The sections the page knows, with their value before anything arrived.
SECTIONS: dict[str, Any] = {
    "map": None,  # views.map_view(...) or None before /map arrived
    "scene": {
        "frame": "map",
        "robot": None,
        "gaze": None,
        "people": [],
        "groups": [],
        "goal": None,
        "path": [],
        "errors": [],
    },
    "planner": {"available": [], "running": [], "explanations": [], "connected": False},
    "conversation": {"conversations": [], "robot_utterances": [], "heard": [], "connected": False},
    "overrides": [],  # newest first: {"id", "time", "action", "args", "ok", "message"}
    # who commands each part (views.ownership_view); error: why there is no table
    "ownership": {"parts": [], "claims": [], "error": "no claims listener yet"},
    # where the conversation gaze planner looks and why (views.gaze_plan_view); known: a state
    # arrived from /conversation_gaze/state
    "gaze_plan": {
        "known": False,
        "enabled": None,
        "target": "",
        "why": "",
        "priorities": [],
        "held_by": "",
        "errors": [],
        "error": "",
    },
    # the planner's autonomy and hold (views.autonomy_view); known: an InteractionState arrived
    "autonomy": {
        "known": False,
        "autonomous": None,
        "external_goals": [],
        "hold_remaining_s": 0.0,
        "hold_reason": "",
        "held": False,
    },
    # social_perception's networks per tracked person (perception.LearnedPerception.view);
    # known: the monitor reads their topics
    "perception": {
        "known": False,
        "running": False,
        "message": "no learned perception running: not read yet",
        "stale_after_s": 2.0,
        "people": [],
        "errors": [],
    },
}


class MonitorState:
    """Thread-safe sections with a global version counter.

    ``server_id`` changes with every process so that a reconnecting page knows the stack (the
    monitor with it) restarted and drops what it drew before.
    """

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._values: dict[str, Any] = copy.deepcopy(SECTIONS)
        self._versions: dict[str, int] = dict.fromkeys(SECTIONS, 0)
        self._version = 0
        self._closed = False
        self.server_id = uuid.uuid4().hex[:12]

    @property
    def version(self) -> int:
        with self._cond:
            return self._version

    def set(self, section: str, value: Any) -> int:
        """Replaces a section (a JSON-able value, not kept by reference); returns the version."""
        if section not in self._values:
            raise KeyError(f"unknown section {section!r}; known: {sorted(self._values)}")
        value = copy.deepcopy(value)
        with self._cond:
            if value != self._values[section]:
                self._version += 1
                self._values[section] = value
                self._versions[section] = self._version
                self._cond.notify_all()
            return self._version

    def get(self, section: str) -> Any:
        """A copy of one section."""
        with self._cond:
            if section not in self._values:
                raise KeyError(f"unknown section {section!r}; known: {sorted(self._values)}")
            return copy.deepcopy(self._values[section])

    def update(self, section: str, fn) -> Any:  # noqa: ANN001 - fn: Callable[[Any], Any]
        """Read-modify-write of a section under the lock: ``set(section, fn(copy))``."""
        with self._cond:
            value = fn(copy.deepcopy(self._values[section]))
            self.set(section, value)
            return value

    def snapshot(self) -> dict[str, Any]:
        """Every section, with the version and the server id."""
        with self._cond:
            return {
                "version": self._version,
                "server_id": self.server_id,
                "sections": copy.deepcopy(self._values),
            }

    def wait_changes(self, since: int, timeout_s: float) -> tuple[int, dict[str, Any]]:
        """Sections changed after version ``since``; waits up to ``timeout_s`` for one.

        Returns (current version, {section: value}); the dict is empty on timeout or close.
        """
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while self._version <= since and not self._closed:
                left = deadline - time.monotonic()
                if left <= 0:
                    break
                self._cond.wait(left)
            changed = {
                s: copy.deepcopy(v) for s, v in self._values.items() if self._versions[s] > since
            }
            return self._version, changed

    @property
    def closed(self) -> bool:
        with self._cond:
            return self._closed

    def close(self) -> None:
        """Wakes every waiter for good (server shutdown)."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()
