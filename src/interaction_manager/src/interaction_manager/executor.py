"""Running one Petri-net plan: marking, knowledge base, events and asynchronous actions.

Semantics (one ``PlanRun`` per started plan; several run concurrently, each with its own marking
and knowledge base):

- **Enabling.** A transition is enabled when each input place holds at least the arc's weight in
  tokens, its guard (if any) is true on the knowledge base, its inputs have been marked for
  ``after_s`` seconds (time since the latest of them went from empty to marked), and, for a
  transition with an ``event``, that event is being handled.
- **Firing** is atomic: consume the input tokens, write ``set`` facts, send ``emit`` outputs,
  cancel the actions named in ``cancel`` (their outcome is ``preempted``), produce the output
  tokens, then start the ``action`` if any. When a cancelled action's route ends the run (a
  terminal place), the firing stops there: no output tokens, no action. An action runs
  asynchronously; when it ends, its outcome puts one token in each place of its route
  (``outcomes``; a missing route uses the ``failed`` one).
- **Steps.** ``step(now)`` runs to quiescence: first every pending action outcome is routed, then
  enabled event-less transitions fire one at a time, then the oldest pending event is handled:
  every transition waiting for it that is enabled fires (at most once each, enabling re-checked
  after each firing); an event that enables nothing is dropped. This repeats until nothing
  changes. Interleaving semantics: concurrent branches progress in the same step, one firing at
  a time.
- **Conflicts.** When several enabled transitions compete for the same tokens, the one with the
  highest ``priority`` fires first, ties broken by declaration order (deterministic).
- **End.** The plan ends when a token reaches a ``terminal`` place (``failed`` wins over
  ``succeeded`` when both are marked): its running actions are cancelled. It fails when it
  deadlocks (no running action and no transition whose input places are marked enough) or
  livelocks (more than MAX_FIRINGS_PER_STEP firings in one step), or when a guard or template
  cannot be evaluated; ``stop()`` ends it as ``stopped``.
"""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from interaction_manager.actions import ActionOutcome, ActionRequest
from interaction_manager.expr import ExpressionError
from interaction_manager.knowledge import RESERVED_KEYS, KnowledgeBase
from interaction_manager.petri import Net, PlanError, Transition

MAX_FIRINGS_PER_STEP = 200
RUNNING, SUCCEEDED, FAILED, STOPPED = "running", "succeeded", "failed", "stopped"


class ActionPort(Protocol):
    """Where a plan's actions go. ``start`` must not block; outcomes come back via deliver()."""

    def start(self, request: ActionRequest) -> None: ...

    def cancel(self, request_id: str) -> None: ...


@dataclass(frozen=True)
class Event:
    """Something that happened: ``person_left`` with ``{"person": "p1"}``, ``intent`` with ..."""

    name: str
    data: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Firing:
    """One entry of a run's history."""

    t: float
    transition: str
    explanation: str
    event: str = ""


@dataclass(frozen=True)
class RunningAction:
    request: ActionRequest
    started_at: float


class PlanRun:
    """One execution of a plan (see the module docstring for the semantics)."""

    _ids = itertools.count(1)

    def __init__(
        self,
        net: Net,
        args: Mapping[str, Any],
        now: float,
        port: ActionPort,
        facts: Mapping[str, Any] | None = None,
    ) -> None:
        unknown = set(args) - set(net.arguments)
        if unknown:
            raise PlanError(
                f"plan {net.name}: unknown argument(s) {sorted(unknown)}; "
                f"arguments: {sorted(net.arguments) or 'none'}"
            )
        values = {**net.arguments, **args}
        missing = sorted(k for k, v in values.items() if v is None)
        if missing:
            raise PlanError(f"plan {net.name}: missing argument(s) {missing}")
        self.net = net
        self.args = dict(values)
        self.kb = KnowledgeBase({**net.knowledge, **values})
        if facts:
            self.kb.update({k: v for k, v in facts.items() if k in RESERVED_KEYS})
        self.kb.update({"now": now})
        self.marking: dict[str, int] = dict(net.initial_marking)
        self._marked_since: dict[str, float] = {p: now for p in self.marking}
        self.state = RUNNING
        self.message = ""
        self.explanation = f"started {net.name}"
        self.started_at = now
        self.ended_at: float | None = None
        self.running: dict[str, RunningAction] = {}
        self.history: deque[Firing] = deque(maxlen=100)
        self._port = port
        self._events: deque[Event] = deque()
        self._outcomes: deque[tuple[str, ActionOutcome]] = deque()
        self._outputs: list[tuple[str, Any]] = []
        self._run_id = next(self._ids)
        self._count = itertools.count(1)
        self._functions: dict[str, Callable[..., Any]] = self.kb.functions()

    # -- inputs -------------------------------------------------------------------------------
    def post_event(self, event: Event) -> None:
        if self.state == RUNNING:
            self._events.append(event)

    def deliver(self, request_id: str, outcome: ActionOutcome) -> None:
        """An action ended; routed at the next step. Outcomes of unknown ids are ignored."""
        if self.state == RUNNING and request_id in self.running:
            self._outcomes.append((request_id, outcome))

    def update_knowledge(self, facts: Mapping[str, Any]) -> None:
        """Facts sent to the plan (manager or ``plans.py send``); declared keys only."""
        allowed = set(self.net.knowledge) | set(self.net.arguments) | set(RESERVED_KEYS)
        unknown = set(facts) - allowed
        if unknown:
            raise PlanError(
                f"plan {self.net.name}: unknown knowledge {sorted(unknown)}; "
                f"known: {sorted(allowed)}"
            )
        self.kb.update(facts)

    def stop(self, now: float, reason: str = "stopped") -> None:
        """End the run now, cancelling its actions."""
        if self.state == RUNNING:
            self._finish(now, STOPPED, reason)

    def drain_outputs(self) -> list[tuple[str, Any]]:
        """The ``emit`` outputs since the last call, in order."""
        out, self._outputs = self._outputs, []
        return out

    # -- execution ----------------------------------------------------------------------------
    def step(self, now: float) -> None:
        """Route outcomes, fire transitions and handle events until nothing changes."""
        if self.state != RUNNING:
            return
        self.kb.update({"now": now, "event": {}})
        try:
            for _ in range(MAX_FIRINGS_PER_STEP):
                if not self._progress(now) or self.state != RUNNING:
                    break
            else:
                self._finish(
                    now, FAILED, f"livelock: more than {MAX_FIRINGS_PER_STEP} firings in one step"
                )
                return
        except ExpressionError as err:
            self._finish(now, FAILED, str(err))
            return
        if self.state == RUNNING and not self.running and not self._could_fire():
            marked = ", ".join(f"{p}={n}" for p, n in self.marking.items() if n) or "empty"
            self._finish(now, FAILED, f"deadlock: no transition can fire from marking {marked}")

    def _progress(self, now: float) -> bool:
        if self._outcomes:
            rid, outcome = self._outcomes.popleft()
            self._route(rid, outcome, now)
            return True
        for t in self._ordered():
            if not t.event and self._enabled(t, now):
                self._fire(t, now)
                return True
        if self._events:
            event = self._events.popleft()
            self.kb.update({"event": {"name": event.name, **event.data}})
            fired = False
            for t in self._ordered():
                if t.event == event.name and self.state == RUNNING and self._enabled(t, now):
                    self._fire(t, now, event.name)
                    fired = True
            self.kb.update({"event": {}})
            if not fired:
                self.history.append(Firing(now, "", f"event {event.name} dropped", event.name))
            return True
        return False

    def _ordered(self) -> list[Transition]:
        order = {t.name: i for i, t in enumerate(self.net.transitions)}
        return sorted(self.net.transitions, key=lambda t: (-t.priority, order[t.name]))

    def _enabled(self, t: Transition, now: float) -> bool:
        if any(self.marking.get(p, 0) < w for p, w in t.inputs.items()):
            return False
        delay = t.after_s
        if t.after_expr is not None:
            value = t.after_expr.evaluate(self.kb.env, self._functions)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not value >= 0:
                raise ExpressionError(f"after_s of transition {t.name!r}: {value!r} is not >= 0 s")
            delay = float(value)
        if delay > 0 and t.inputs:
            since = max(self._marked_since.get(p, now) for p in t.inputs)
            if now - since < delay:
                return False
        if t.guard is None:
            return True
        try:
            return bool(t.guard.evaluate(self.kb.env, self._functions))
        except ExpressionError as err:
            raise ExpressionError(f"guard of transition {t.name!r}: {err}") from None

    def _could_fire(self) -> bool:
        """Whether some transition's input places hold enough tokens (guards and events aside)."""
        return any(
            all(self.marking.get(p, 0) >= w for p, w in t.inputs.items())
            for t in self.net.transitions
        )

    def _render(self, t: Transition, what: str, template: Any) -> Any:
        try:
            return template.render(self.kb.env, self._functions)
        except ExpressionError as err:
            raise ExpressionError(f"{what} of transition {t.name!r}: {err}") from None

    def _fire(self, t: Transition, now: float, event: str = "") -> None:
        for p, w in t.inputs.items():
            self.marking[p] -= w
            if self.marking[p] == 0:
                self._marked_since.pop(p, None)
        for key, value in t.set.items():
            self.kb.update({key: self._render(t, f"set.{key}", value)})
        explanation = str(self._render(t, "explain", t.explain)) if t.explain else t.name
        self.explanation = explanation
        for key, value in t.emit.items():
            self._outputs.append((key, self._render(t, f"emit.{key}", value)))
        for rid, ra in list(self.running.items()):
            if ra.request.transition in t.cancel:
                self._port.cancel(rid)
                self._route(rid, ActionOutcome("preempted", f"cancelled by {t.name}"), now)
        if self.state != RUNNING:  # a cancelled action's route ended the run: nothing more
            return
        self._produce(t.outputs, now)
        self.history.append(Firing(now, t.name, explanation, event))
        if t.action:
            params = self._render(t, "action", t.action.params)
            rid = f"{self.net.name}/{t.name}#{self._run_id}.{next(self._count)}"
            request = ActionRequest(rid, self.net.name, t.name, t.action.kind, params, explanation)
            self.running[rid] = RunningAction(request, now)
            self._port.start(request)
        self._check_terminal(now)

    def _produce(self, places: Mapping[str, int], now: float) -> None:
        for p, w in places.items():
            if self.marking.get(p, 0) == 0:
                self._marked_since[p] = now
            self.marking[p] = self.marking.get(p, 0) + w

    def _route(self, rid: str, outcome: ActionOutcome, now: float) -> None:
        ra = self.running.pop(rid, None)
        if ra is None:
            return
        t = self.net.transition(ra.request.transition)
        assert t.action is not None  # only transitions with actions start requests
        cause = ""  # why, if this outcome is what ends the run
        if outcome.outcome != "succeeded":
            cause = f"{ra.request.kind} of transition {t.name!r} {outcome.outcome}" + (
                f": {outcome.message}" if outcome.message else ""
            )
        self.history.append(
            Firing(now, t.name, f"{ra.request.kind} {outcome.outcome} {outcome.message}".strip())
        )
        self._produce({p: 1 for p in t.action.outcomes[outcome.outcome]}, now)
        self._check_terminal(now, cause)

    def _check_terminal(self, now: float, cause: str = "") -> None:
        """End the run if a terminal place is marked; a failure names ``cause`` (the action
        outcome that put the token there) or else the place and the latest explanation."""
        reached = {state for p, state in self.net.terminal.items() if self.marking.get(p, 0) > 0}
        if FAILED in reached:
            place = next(
                p for p, s in self.net.terminal.items() if s == FAILED and self.marking.get(p)
            )
            self._finish(now, FAILED, cause or f"reached {place}: {self.explanation}")
        elif SUCCEEDED in reached:
            place = next(
                p for p, s in self.net.terminal.items() if s == SUCCEEDED and self.marking.get(p)
            )
            self._finish(now, SUCCEEDED, f"reached {place}")

    def _finish(self, now: float, state: str, message: str) -> None:
        self.state, self.message, self.ended_at = state, message, now
        for rid in list(self.running):
            self._port.cancel(rid)
        self.running.clear()
        self._events.clear()
        self._outcomes.clear()
        self.explanation = f"{self.net.name} {state}: {message}"
        self.history.append(Firing(now, "", self.explanation))
