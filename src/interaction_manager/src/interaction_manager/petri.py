"""Petri-net plans: the file format, its validation, and the net's structure.

A plan is a place/transition net in YAML (the package README has the full format):

```yaml
name: approach_and_greet
description: Join a person who wants to interact, look at them, wave and greet.
arguments: {target: null}            # start arguments; null: required
knowledge: {greeted: false}          # the plan's own facts (initial values)
places: [start, approaching, near, done, failed]
initial_marking: {start: 1}
terminal: {done: succeeded, failed: failed}
transitions:
  - name: approach
    inputs: [start]                  # or {start: 1}; weights are integers 1..MAX_ARC_WEIGHT
    outputs: [approaching]           # tokens produced when it fires
    guard: "present(target)"         # safe expression on the knowledge base
    action: {kind: navigate, target_type: person, target_id: "${target}", mode: join}
    outcomes: {succeeded: near, failed: failed}   # where the action's outcome puts a token
    explain: "approaching person ${target}"
```

Loading checks everything that can be checked before running: unknown places in arcs, outcomes
and the marking, arc weights that are not integers in 1..MAX_ARC_WEIGHT (an "unbounded" weight),
a missing or empty initial marking, unknown action kinds and parameters, guards and templates
naming unknown knowledge or functions, unknown fields (typos). The error names the file, the
transition and the field, and lists what exists.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from interaction_manager.actions import ACTION_KINDS, OUTCOMES
from interaction_manager.expr import Expression, ExpressionError, Template
from interaction_manager.knowledge import FUNCTION_NAMES, RESERVED_KEYS

MAX_ARC_WEIGHT = 10  # largest arc weight (tokens) a plan may use
TERMINAL_STATES = ("succeeded", "failed")


class PlanError(ValueError):
    """A malformed plan. The message names the source, the element and the field."""


@dataclass(frozen=True)
class ActionSpec:
    kind: str
    params: Template  # rendered against the knowledge base when the transition fires
    outcomes: dict[str, tuple[str, ...]]  # every outcome of OUTCOMES -> places getting a token


@dataclass(frozen=True)
class Transition:
    name: str
    inputs: dict[str, int]
    outputs: dict[str, int]
    guard: Expression | None = None
    event: str = ""  # fires only while handling this event ("" = no event)
    after_s: float = 0.0  # enabled only once its inputs have been marked this long (s)
    after_expr: Expression | None = None  # after_s given as an expression ("${period_s}")
    priority: int = 0  # conflicts: higher first, then declaration order
    action: ActionSpec | None = None
    set: dict[str, Template] = field(default_factory=dict)  # knowledge written when it fires
    emit: dict[str, Template] = field(default_factory=dict)  # plan outputs sent when it fires
    cancel: tuple[str, ...] = ()  # transitions whose running actions it cancels
    explain: Template | None = None  # why: text of the interaction state


@dataclass(frozen=True)
class Net:
    """A validated plan. Immutable: each run gets its own marking and knowledge base."""

    name: str
    description: str
    arguments: dict[str, Any]  # name -> default (None: required)
    knowledge: dict[str, Any]
    places: tuple[str, ...]
    initial_marking: dict[str, int]
    terminal: dict[str, str]  # place -> "succeeded" | "failed"
    transitions: tuple[Transition, ...]
    source: str = "<string>"

    @property
    def capabilities(self) -> frozenset[str]:
        """The action servers this plan uses (e.g. "/behaviour/navigate")."""
        return frozenset(
            ACTION_KINDS[t.action.kind].capability
            for t in self.transitions
            if t.action and ACTION_KINDS[t.action.kind].capability
        )

    def transition(self, name: str) -> Transition:
        for t in self.transitions:
            if t.name == name:
                return t
        raise KeyError(name)


_NET_FIELDS = {
    "name", "description", "arguments", "knowledge", "places", "initial_marking", "terminal",
    "transitions",
}  # fmt: skip
_TRANSITION_FIELDS = {
    "name", "inputs", "outputs", "guard", "event", "after_s", "priority", "action", "outcomes",
    "set", "emit", "cancel", "explain",
}  # fmt: skip


def load_net(path: str | Path) -> Net:
    """Load and validate one plan file."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise PlanError(f"{path.name}: cannot read the plan: {err}") from None
    return net_from_dict(data, source=path.name)


def load_library(folder: str | Path) -> dict[str, Net]:
    """Every ``*.yaml`` plan of a folder, by name; the first bad file raises PlanError."""
    nets: dict[str, Net] = {}
    for path in sorted(Path(folder).glob("*.yaml")):
        net = load_net(path)
        if net.name in nets:
            raise PlanError(
                f"{path.name}: plan name {net.name!r} already used by {nets[net.name].source}"
            )
        nets[net.name] = net
    return nets


def net_from_dict(data: Any, source: str = "<string>") -> Net:
    """Validate a parsed plan; PlanError names ``source``, the element and the field."""

    def fail(where: str, message: str) -> PlanError:
        return PlanError(f"{source}: {where}: {message}")

    if not isinstance(data, Mapping):
        raise fail("plan", f"expected a mapping, got {type(data).__name__}")
    unknown = set(data) - _NET_FIELDS
    if unknown:
        raise fail("plan", f"unknown field(s) {sorted(unknown)}; allowed: {sorted(_NET_FIELDS)}")
    name = data.get("name")
    if not isinstance(name, str) or not name.isidentifier():
        raise fail("name", f"{name!r} is not an identifier (letters, digits, _)")

    places_raw = data.get("places")
    if not isinstance(places_raw, list) or not places_raw:
        raise fail("places", "expected a non-empty list of place names")
    places = tuple(str(p) for p in places_raw)
    if len(set(places)) != len(places):
        dup = sorted({p for p in places if places.count(p) > 1})
        raise fail("places", f"duplicate place(s) {dup}")

    def place(where: str, p: Any) -> str:
        if p not in places:
            raise fail(where, f"unknown place {p!r}; places: {', '.join(places)}")
        return str(p)

    def weights(where: str, arcs: Any, allow_empty: bool = True) -> dict[str, int]:
        if arcs is None:
            arcs = []
        if isinstance(arcs, str):
            arcs = [arcs]
        if isinstance(arcs, list):
            arcs = {a: arcs.count(a) for a in arcs}
        if not isinstance(arcs, Mapping):
            raise fail(
                where, f"expected a list of places or a mapping place -> weight, got {arcs!r}"
            )
        out: dict[str, int] = {}
        for p, w in arcs.items():
            place(where, p)
            bad = isinstance(w, bool) or not isinstance(w, (int, float))
            if bad or not (isinstance(w, int) or (math.isfinite(w) and w == int(w))):
                raise fail(f"{where}[{p}]", f"weight {w!r} is not an integer (1..{MAX_ARC_WEIGHT})")
            if not 1 <= int(w) <= MAX_ARC_WEIGHT:
                raise fail(f"{where}[{p}]", f"weight {w!r} is outside 1..{MAX_ARC_WEIGHT}")
            out[str(p)] = int(w)
        if not out and not allow_empty:
            raise fail(where, "expected at least one place")
        return out

    marking = weights("initial_marking", data.get("initial_marking"))
    if not marking:
        raise fail("initial_marking", "missing or empty: a plan must start with at least one token")

    terminal_raw = data.get("terminal") or {}
    if not isinstance(terminal_raw, Mapping) or not terminal_raw:
        raise fail("terminal", "expected a mapping place -> succeeded|failed (at least one)")
    terminal: dict[str, str] = {}
    for p, state in terminal_raw.items():
        place("terminal", p)
        if state not in TERMINAL_STATES:
            raise fail(f"terminal[{p}]", f"{state!r} is not one of {', '.join(TERMINAL_STATES)}")
        terminal[str(p)] = state

    arguments = data.get("arguments") or {}
    knowledge = data.get("knowledge") or {}
    for where, d in (("arguments", arguments), ("knowledge", knowledge)):
        if not isinstance(d, Mapping):
            raise fail(where, f"expected a mapping name -> value, got {d!r}")
        for k in d:
            if not str(k).isidentifier() or k in RESERVED_KEYS:
                raise fail(
                    where, f"{k!r} is not an identifier or is reserved ({sorted(RESERVED_KEYS)})"
                )
    overlap = set(arguments) & set(knowledge)
    if overlap:
        raise fail("knowledge", f"{sorted(overlap)} are already arguments")
    names = set(arguments) | set(knowledge) | set(RESERVED_KEYS)

    def expr(where: str, text: Any) -> Expression:
        try:
            return Expression.parse(text, names, FUNCTION_NAMES)
        except ExpressionError as err:
            raise fail(where, str(err)) from None

    def template(where: str, value: Any) -> Template:
        try:
            return Template.parse(value, names, FUNCTION_NAMES)
        except ExpressionError as err:
            raise fail(where, str(err)) from None

    raw_transitions = data.get("transitions")
    if not isinstance(raw_transitions, list) or not raw_transitions:
        raise fail("transitions", "expected a non-empty list")
    transitions: list[Transition] = []
    seen: set[str] = set()
    for i, t in enumerate(raw_transitions):
        if not isinstance(t, Mapping):
            raise fail(f"transitions[{i}]", f"expected a mapping, got {t!r}")
        tname = t.get("name")
        at = f"transition {tname!r}" if isinstance(tname, str) else f"transitions[{i}]"
        if not isinstance(tname, str) or not tname:
            raise fail(at, "missing name")
        if tname in seen:
            raise fail(at, "duplicate transition name")
        seen.add(tname)
        unknown = set(t) - _TRANSITION_FIELDS
        if unknown:
            raise fail(
                at, f"unknown field(s) {sorted(unknown)}; allowed: {sorted(_TRANSITION_FIELDS)}"
            )
        event = t.get("event") or ""
        if not isinstance(event, str):
            raise fail(f"{at}.event", f"expected an event name, got {event!r}")
        inputs = weights(f"{at}.inputs", t.get("inputs"))
        if not inputs and not event:
            raise fail(
                f"{at}.inputs", "a transition without an event needs at least one input place"
            )
        after_s = t.get("after_s", 0.0)
        after_expr = None
        if isinstance(after_s, str):  # an expression on the knowledge base: "${period_s}"
            after_expr = expr(f"{at}.after_s", after_s.strip().removeprefix("${").removesuffix("}"))
            after_s = 0.0
        elif (
            isinstance(after_s, bool)
            or not isinstance(after_s, (int, float))
            or not (math.isfinite(after_s) and after_s >= 0)
        ):
            raise fail(f"{at}.after_s", f"{after_s!r} is not a finite number of seconds >= 0")
        priority = t.get("priority", 0)
        if isinstance(priority, bool) or not isinstance(priority, int):
            raise fail(f"{at}.priority", f"{priority!r} is not an integer")
        action = None
        if "action" in t:
            action = _action(t, at, place, template, fail)
        elif "outcomes" in t:
            raise fail(f"{at}.outcomes", "outcomes without an action")
        for key in ("set", "emit"):
            if not isinstance(t.get(key, {}), Mapping):
                raise fail(f"{at}.{key}", f"expected a mapping name -> value, got {t.get(key)!r}")
        sets = {str(k): template(f"{at}.set.{k}", v) for k, v in (t.get("set") or {}).items()}
        for k in sets:
            if k not in knowledge and k not in arguments:
                raise fail(f"{at}.set.{k}", f"unknown knowledge {k!r}; declare it under knowledge:")
        cancel = t.get("cancel") or []
        if isinstance(cancel, str):
            cancel = [cancel]
        transitions.append(
            Transition(
                name=tname,
                inputs=inputs,
                outputs=weights(f"{at}.outputs", t.get("outputs")),
                guard=expr(f"{at}.guard", t["guard"]) if t.get("guard") is not None else None,
                event=event,
                after_s=float(after_s),
                after_expr=after_expr,
                priority=priority,
                action=action,
                set=sets,
                emit={
                    str(k): template(f"{at}.emit.{k}", v) for k, v in (t.get("emit") or {}).items()
                },
                cancel=tuple(str(c) for c in cancel),
                explain=template(f"{at}.explain", t["explain"]) if "explain" in t else None,
            )
        )
    with_actions = {t.name for t in transitions if t.action}
    for t in transitions:
        for c in t.cancel:
            if c not in with_actions:
                raise fail(
                    f"transition {t.name!r}.cancel",
                    f"{c!r} is not a transition with an action; those are {sorted(with_actions)}",
                )
    return Net(
        name=name,
        description=str(data.get("description", "")),
        arguments=dict(arguments),
        knowledge=dict(knowledge),
        places=places,
        initial_marking=marking,
        terminal=terminal,
        transitions=tuple(transitions),
        source=source,
    )


def _action(t: Mapping[str, Any], at: str, place, template, fail) -> ActionSpec:  # noqa: ANN001
    """Check an action: its kind, parameters and outcome routes."""
    raw = t["action"]
    if not isinstance(raw, Mapping) or "kind" not in raw:
        raise fail(f"{at}.action", f"expected a mapping with a kind, got {raw!r}")
    kind = raw["kind"]
    if kind not in ACTION_KINDS:
        raise fail(f"{at}.action", f"unknown action {kind!r}; known: {', '.join(ACTION_KINDS)}")
    spec = ACTION_KINDS[kind]
    params = {k: v for k, v in raw.items() if k != "kind"}
    unknown = set(params) - spec.required - spec.optional
    if unknown:
        allowed = sorted(spec.required | spec.optional)
        raise fail(
            f"{at}.action", f"unknown parameter(s) {sorted(unknown)} of {kind}; allowed: {allowed}"
        )
    missing = spec.required - set(params)
    if missing:
        raise fail(f"{at}.action", f"{kind} needs parameter(s) {sorted(missing)}")
    routes_raw = t.get("outcomes")
    if not isinstance(routes_raw, Mapping):
        raise fail(
            f"{at}.outcomes", "an action needs outcomes: {succeeded: PLACE, failed: PLACE, ...}"
        )
    for key in ("succeeded", "failed"):
        if key not in routes_raw:
            raise fail(f"{at}.outcomes", f"missing route for {key!r} (use [] to drop the token)")
    routes: dict[str, tuple[str, ...]] = {}
    for outcome, dest in routes_raw.items():
        if outcome not in OUTCOMES:
            raise fail(
                f"{at}.outcomes", f"unknown outcome {outcome!r}; outcomes: {', '.join(OUTCOMES)}"
            )
        dest_list = [] if dest is None else [dest] if isinstance(dest, str) else dest
        if not isinstance(dest_list, list):
            raise fail(
                f"{at}.outcomes.{outcome}", f"expected a place or a list of places, got {dest!r}"
            )
        routes[outcome] = tuple(place(f"{at}.outcomes.{outcome}", p) for p in dest_list)
    for outcome in OUTCOMES:
        routes.setdefault(outcome, routes["failed"])
    return ActionSpec(kind=kind, params=template(f"{at}.action", params), outcomes=routes)
