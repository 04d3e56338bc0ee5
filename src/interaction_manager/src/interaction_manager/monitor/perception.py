"""The learned perception nodes' latest outputs per person, and the page's "perception" section
(ROS-free).

social_perception's nodes publish per person under ``/humans/persons/<id>/``: the willingness
network's action and probabilities (wait, look, greet), the engagement network's value (0..1)
and REP-155 level, and, while the person speaks, the addressee network's class and
probabilities (robot, left, right). The ROS adapter (``ros_monitor``) puts each message here with
the time it came (the monitor's clock, so that the age says how long the node has been silent);
``view`` gives the page:

- per tracked person, the latest output of each network with its age (0.1 s; whole seconds once
  stale) and ``stale`` once older than ``stale_after_s``;
- bad input is kept as the person's latest output, marked ``valid`` false with the reason
  (probabilities that are not finite, not 3 of them or not in [0, 1], an unknown action or
  class, a message naming another person than its topic's): nothing not finite reaches the JSON;
- an output for a person not tracked (a message late after they left) is dropped, and
  ``errors`` says so (the last few, for ``ERRORS_KEPT_S``);
- ``running`` false and ``message`` "no learned perception running ..." when no network said
  anything within ``stale_after_s`` (the default stack runs the geometric estimators: nothing
  publishes).

Example:
    >>> lp = LearnedPerception(stale_after_s=2.0)
    >>> lp.track(["p1"])
    >>> lp.put_willingness("p1", 10.0, "greet", [0.1, 0.2, 0.7])
    True
    >>> w = lp.view(10.5)["people"][0]["willingness"]
    >>> w["action"], w["probabilities"][2], w["age_s"], w["stale"]
    ('greet', ['greet', 0.7], 0.5, False)
"""

from __future__ import annotations

import math
import threading
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from spring_common.people import Engagement

WILLINGNESS_ACTIONS = ("wait", "look", "greet")  # spring_nvb_msgs/Willingness, in order
ADDRESSEE_CLASSES = ("robot", "left", "right")  # spring_nvb_msgs/Addressee, in order
NOT_RUNNING = "no learned perception running"
ERRORS_KEPT = 5  # problems listed at most (newest first)
ERRORS_KEPT_S = 30.0  # a problem is listed this long after it was seen (s)


@dataclass
class _Output:
    t: float  # when it came (s, the caller's clock)
    fields: dict[str, Any] = field(default_factory=dict)  # JSON-able; empty when invalid
    error: str = ""  # why it is invalid ("" when valid)


def _probabilities(
    values: Sequence[float], names: tuple[str, ...]
) -> tuple[list[list], str]:
    """[[name, p], ...] rounded to 0.01, or ([], why) when they cannot be shown."""
    try:
        ps = [float(v) for v in values]
    except (TypeError, ValueError):
        return [], f"probabilities {values!r} are not numbers"
    if len(ps) != len(names):
        return [], f"{len(ps)} probabilities, expected {len(names)}"
    if not all(math.isfinite(p) for p in ps):
        return [], f"probabilities not finite: {ps}"
    if not all(-1e-6 <= p <= 1.0 + 1e-6 for p in ps):
        return [], f"probabilities not in [0, 1]: {[round(p, 3) for p in ps]}"
    return [[n, round(min(max(p, 0.0), 1.0), 2)] for n, p in zip(names, ps, strict=True)], ""


def _named(pid: str, person_id: str, what: str) -> str:
    """Why a message on ``pid``'s topic is not ``pid``'s ("" when it is, or names no one)."""
    if person_id and person_id != pid:
        return f"{what} on {pid}'s topic names {person_id!r}"
    return ""


class LearnedPerception:
    """The latest learned outputs of the tracked people (thread-safe: subscriber threads put,
    the scene timer reads).

    Args:
        stale_after_s: an output older than this is shown stale (s).
        source: what the "not running" message names as the topics read.
    """

    def __init__(self, stale_after_s: float = 2.0, source: str = "") -> None:
        if not (isinstance(stale_after_s, int | float) and math.isfinite(stale_after_s)
                and stale_after_s > 0):
            raise ValueError(f"LearnedPerception: stale_after_s={stale_after_s!r} must be > 0")
        self.stale_after_s = float(stale_after_s)
        self.source = source
        self._lock = threading.Lock()
        self._tracked: list[str] = []
        self._out: dict[str, dict[str, _Output]] = {}  # pid -> kind -> output
        self._last_t: float | None = None  # when any output last came
        self._errors: list[tuple[float, str]] = []  # (time, text), newest first

    # ---- inputs ------------------------------------------------------------------------------
    def track(self, ids: Iterable[str]) -> None:
        """The people now tracked: the outputs of everyone else are forgotten."""
        ids = list(dict.fromkeys(ids))
        with self._lock:
            self._tracked = ids
            for pid in [p for p in self._out if p not in ids]:
                del self._out[pid]

    def put_willingness(
        self, pid: str, t: float, action: str, probabilities: Sequence[float], person_id: str = ""
    ) -> bool:
        """The willingness network's output for ``pid``; False when dropped (``pid`` untracked)."""
        return self._put_choice(pid, t, "willingness", "action", action, probabilities,
                                WILLINGNESS_ACTIONS, person_id)

    def put_engagement_value(self, pid: str, t: float, value: float) -> bool:
        """The engagement network's value (0..1) for ``pid``."""
        ok = isinstance(value, int | float) and math.isfinite(value) and -1e-6 <= value <= 1 + 1e-6
        why = "" if ok else f"engagement value {value!r} not in [0, 1]"
        fields_ = {"value": round(min(max(float(value), 0.0), 1.0), 2)} if ok else {}
        return self._put(pid, "engagement_value", _Output(t, fields_, why))

    def put_engagement_level(self, pid: str, t: float, level: int) -> bool:
        """The engagement network's level (hri_msgs/EngagementLevel code) for ``pid``."""
        try:
            name = Engagement(level).name.lower()
        except (ValueError, TypeError):
            return self._put(pid, "engagement_level",
                             _Output(t, {}, f"engagement level {level!r} is not a REP-155 code"))
        return self._put(pid, "engagement_level", _Output(t, {"level": name}))

    def put_addressee(
        self, pid: str, t: float, addressee: str, probabilities: Sequence[float],
        person_id: str = "",
    ) -> bool:
        """The addressee network's output for ``pid`` (published while ``pid`` speaks)."""
        return self._put_choice(pid, t, "addressee", "addressee", addressee, probabilities,
                                ADDRESSEE_CLASSES, person_id)

    def _put_choice(self, pid: str, t: float, kind: str, key: str, choice: str,
                    probabilities: Sequence[float], classes: Sequence[str],
                    person_id: str) -> bool:
        """A classifier's output: its choice among ``classes`` and their probabilities."""
        ps, why = _probabilities(probabilities, classes)
        why = _named(pid, person_id, kind) or why
        if not why and choice not in classes:
            why = f"unknown {key} {choice!r}"
        return self._put(pid, kind, _Output(
            t, {} if why else {key: choice, "probabilities": ps}, why))

    def _put(self, pid: str, kind: str, out: _Output) -> bool:
        with self._lock:
            if self._last_t is None or out.t > self._last_t:
                self._last_t = out.t
            if pid not in self._tracked:
                self._note(out.t, f"ignored {kind.replace('_', ' ')} of {pid!r}: not tracked")
                return False
            self._out.setdefault(pid, {})[kind] = out
            if out.error:
                self._note(out.t, f"{pid}: {out.error}")
            return True

    def _note(self, t: float, text: str) -> None:
        self._errors = [(t, text)] + [e for e in self._errors if e[1] != text]
        del self._errors[ERRORS_KEPT:]

    # ---- the page's section ------------------------------------------------------------------
    def _age(self, now: float, t: float) -> tuple[float, bool]:
        age = max(0.0, now - t)
        stale = age > self.stale_after_s
        # fresh: tenths; stale: whole seconds, so that a silent node pushes once a second
        return (float(math.floor(age)) if stale else round(age, 1)), stale

    def _entry(
        self, now: float, parts: Sequence[_Output], empty: dict[str, Any]
    ) -> dict[str, Any] | None:
        """One network's column from its outputs (engagement: value and level), ``empty``'s
        keys always there: the oldest part's age, stale if any part is, invalid if any is."""
        if not parts:
            return None
        age, stale = self._age(now, min(p.t for p in parts))
        entry: dict[str, Any] = dict(empty)
        for p in parts:
            entry.update(p.fields)
        errors = [p.error for p in parts if p.error]
        return {**entry, "age_s": age, "stale": stale, "valid": not errors,
                "error": "; ".join(errors)}

    def view(self, now: float, speaking: Iterable[str] = ()) -> dict[str, Any]:
        """The "perception" section at time ``now`` (the clock of the ``put`` calls);
        ``speaking``: the ids of the tracked people speaking now."""
        speaking = set(speaking)
        with self._lock:
            last_t, tracked = self._last_t, list(self._tracked)
            outs = {pid: dict(kinds) for pid, kinds in self._out.items()}
            errors = [text for t, text in self._errors if now - t <= ERRORS_KEPT_S]
        running = last_t is not None and now - last_t <= self.stale_after_s
        if last_t is None:
            message = f"{NOT_RUNNING}: no output yet" + (f" ({self.source})" if self.source else "")
        elif not running:
            message = f"{NOT_RUNNING}: no output for {math.floor(now - last_t):.0f} s"
        else:
            message = ""
        people = []
        if last_t is not None:
            for pid in sorted(tracked):
                kinds = outs.get(pid, {})

                def parts(*names: str, kinds: dict = kinds) -> list[_Output]:
                    return [kinds[k] for k in names if k in kinds]

                people.append({
                    "id": pid,
                    "speaking": pid in speaking,
                    "willingness": self._entry(now, parts("willingness"),
                                               {"action": None, "probabilities": []}),
                    "engagement": self._entry(now, parts("engagement_value", "engagement_level"),
                                              {"value": None, "level": None}),
                    "addressee": self._entry(now, parts("addressee"),
                                             {"addressee": None, "probabilities": []}),
                })
        return {
            "known": True,
            "running": running,
            "message": message,
            "stale_after_s": self.stale_after_s,
            "people": people,
            "errors": errors,
        }


def unavailable_view(why: str, stale_after_s: float) -> dict[str, Any]:
    """The section when the learned topics cannot be read at all (``why``)."""
    return {"known": True, "running": False, "message": f"{NOT_RUNNING}: {why}",
            "stale_after_s": stale_after_s, "people": [], "errors": []}
