"""Overrides from the page: validated against what the page shows, then handed to a handler.

An override is a name and a JSON object of arguments. Validation happens here, before any
handler runs, so that a bad request changes nothing and answers with a readable error:

- ``start_plan``  {"plan": NAME, "args": {KEY: VALUE, ...} | "KEY=VALUE ..."}: NAME must be an
  available plan that is not running; KEYs must be the plan's arguments; required ones present.
- ``stop_plan``   {"plan": NAME}: NAME must be running.
- ``start_interaction`` / ``start_conversation``  {"person": ID}: ID must be a tracked person.

The handlers (set by the ROS adapter: service calls to the interaction manager) get the
normalised arguments and return a message, or raise :class:`OverrideError`. Every outcome, good
or bad (except a missing or wrong token, answered before this), is logged newest first in the
``overrides`` section so the page shows it.
"""

from __future__ import annotations

import re
import shlex
import threading
import time
from collections.abc import Callable, Mapping
from typing import Any

from interaction_manager.monitor.state import MonitorState
from interaction_manager.monitor.views import push_newest

_KEY_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_MAX_VALUE_CHARS = 500

Handler = Callable[[dict[str, Any]], str]


class OverrideError(Exception):
    """A refused or failed override; ``status`` is the HTTP status that answers it."""

    def __init__(self, message: str, status: int = 400) -> None:
        super().__init__(message)
        self.status = status


def parse_args(raw: Any) -> dict[str, str]:
    """Plan arguments from a JSON object or a "key=value key=value" string (shell quoting for
    values with spaces), values as strings.

    >>> parse_args("target=p1 timeout_s=30 greeting='Hello there'")
    {'target': 'p1', 'timeout_s': '30', 'greeting': 'Hello there'}
    """
    if raw is None or raw == "":
        return {}
    if isinstance(raw, str):
        pairs = {}
        try:
            words = shlex.split(raw)
        except ValueError as err:
            raise OverrideError(f"arguments {raw!r}: {err}") from err
        for word in words:
            key, sep, value = word.partition("=")
            if not sep:
                raise OverrideError(f"argument {word!r} is not of the form key=value")
            pairs[key] = value
        raw = pairs
    if not isinstance(raw, Mapping):
        raise OverrideError(f"args must be an object or 'key=value ...', not {type(raw).__name__}")
    out: dict[str, str] = {}
    for key, value in raw.items():
        if not isinstance(key, str) or not _KEY_RE.match(key):
            raise OverrideError(f"argument name {key!r} is not an identifier")
        if isinstance(value, bool):
            value = "true" if value else "false"
        elif isinstance(value, int | float):
            value = repr(value)
        if not isinstance(value, str):
            raise OverrideError(f"argument {key}: {type(value).__name__} values are not allowed")
        if len(value) > _MAX_VALUE_CHARS or any(ord(c) < 32 for c in value):
            raise OverrideError(f"argument {key}: value too long or with control characters")
        out[key] = value
    return out


def _text(args: Mapping[str, Any], key: str) -> str:
    value = args.get(key)
    if not isinstance(value, str) or not value.strip():
        raise OverrideError(f"missing '{key}' (a non-empty string)")
    return value.strip()


class Overrides:
    """Validates override requests against ``state`` and runs the registered handlers."""

    NAMES = ("start_plan", "stop_plan", "start_interaction", "start_conversation")

    def __init__(self, state: MonitorState, max_log: int = 20) -> None:
        self._state = state
        self._max_log = max_log
        self._handlers: dict[str, Handler] = {}
        self._missing: dict[str, str] = {}
        self._lock = threading.Lock()  # one override at a time: no interleaved start/stop
        self._count = 0

    def set_handler(self, name: str, handler: Handler | None, missing: str = "") -> None:
        """Registers (or, with None, removes) the handler of ``name``; ``missing`` says why
        there is none (shown as the error while it is absent)."""
        if name not in self.NAMES:
            raise ValueError(f"unknown override {name!r}; known: {list(self.NAMES)}")
        if handler is None:
            self._handlers.pop(name, None)
            self._missing[name] = missing or f"no handler for {name}"
        else:
            self._handlers[name] = handler
            self._missing.pop(name, None)

    def validate(self, name: str, args: Any) -> dict[str, Any]:
        """Normalised arguments, or OverrideError (400 bad arguments, 404 unknown override,
        409 conflicting with the current state)."""
        if name not in self.NAMES:
            raise OverrideError(f"unknown override {name!r}; known: {', '.join(self.NAMES)}", 404)
        if not isinstance(args, Mapping):
            raise OverrideError("the request body must be a JSON object")
        if name in ("start_plan", "stop_plan"):
            return self._validate_plan(name, args)
        person = _text(args, "person")
        people = [p["id"] for p in self._state.get("scene")["people"]]
        if person not in people:
            known = ", ".join(people) or "nobody"
            raise OverrideError(f"person {person!r} is not tracked now (tracked: {known})")
        return {"person": person}

    def _validate_plan(self, name: str, args: Mapping[str, Any]) -> dict[str, Any]:
        plan = _text(args, "plan")
        planner = self._state.get("planner")
        running = {p["name"] for p in planner["running"]}
        available = {p["name"]: p for p in planner["available"]}
        if name == "stop_plan":
            if plan not in running:
                now = ", ".join(sorted(running)) or "none"
                raise OverrideError(f"plan {plan!r} is not running (running: {now})", 409)
            return {"plan": plan}
        if plan not in available:
            known = ", ".join(sorted(available)) or "none (is the interaction manager running?)"
            raise OverrideError(f"unknown plan {plan!r}; available: {known}")
        if plan in running:
            raise OverrideError(f"plan {plan!r} is already running; stop it first", 409)
        plan_args = parse_args(args.get("args"))
        declared = available[plan].get("arguments")
        if declared is None:  # its arguments are not known (yet): the manager checks them
            return {"plan": plan, "args": plan_args}
        unknown = sorted(set(plan_args) - set(declared))
        if unknown:
            raise OverrideError(
                f"plan {plan}: unknown argument(s) {', '.join(unknown)}; "
                f"its arguments: {', '.join(sorted(declared)) or 'none'}"
            )
        missing = sorted(k for k, d in declared.items() if d is None and not plan_args.get(k))
        if missing:
            raise OverrideError(f"plan {plan}: missing required argument(s) {', '.join(missing)}")
        return {"plan": plan, "args": plan_args}

    def execute(self, name: str, args: Any) -> dict[str, Any]:
        """Validates and runs one override; returns the logged outcome
        ({"id", "time", "action", "args", "ok", "message", "status"})."""
        with self._lock:
            self._count += 1
            entry: dict[str, Any] = {
                "id": self._count,
                "time": round(time.time(), 3),
                "action": name,
                "args": args if isinstance(args, dict) else {},
            }
            try:
                clean = self.validate(name, args)
                entry["args"] = clean
                handler = self._handlers.get(name)
                if handler is None:
                    raise OverrideError(self._missing.get(name, f"no handler for {name}"), 503)
                message = handler(clean)
                entry.update(ok=True, status=200, message=str(message))
            except OverrideError as err:
                entry.update(ok=False, status=err.status, message=str(err))
            except Exception as err:  # a failing handler must not kill the server
                entry.update(ok=False, status=502, message=f"{name} failed: {err}")
            if name in self.NAMES:
                self._state.update("overrides", lambda log: push_newest(log, entry, self._max_log))
            return entry
