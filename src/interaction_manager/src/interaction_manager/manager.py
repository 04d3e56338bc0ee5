"""The plan manager: a library of nets, their runs, and the routing of state, events and actions.

In the style of the ROS Petri-Net planner's controller: it lists the available plans, starts and
stops them by name with arguments, sends data and events to running plans, collects their
outputs, and keeps every plan's knowledge base in sync with the social and dialogue state. It
serves the built-in actions itself (``wait``, ``start_plan``, ``stop_plan``) and passes the others
(``navigate``, ``look_at``, ``gesture``, ``say``) to a :class:`BehaviourPort`. ROS-free: the node
(``ros_manager.py``) feeds it time, state and outcomes, which may arrive from other threads
(``deliver`` is thread-safe; everything else runs on the node's timer).
"""

from __future__ import annotations

import queue
from collections import deque
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from interaction_manager.actions import ACTION_KINDS, ActionOutcome, ActionRequest
from interaction_manager.executor import FAILED, RUNNING, STOPPED, SUCCEEDED, Event, PlanRun
from interaction_manager.petri import Net, PlanError

FINISHED_KEPT = 200  # ended runs kept for summaries: a robot running for days ends thousands


class BehaviourPort(Protocol):
    """Runs robot behaviours. ``start`` must not block and calls ``done`` exactly once."""

    def start(self, request: ActionRequest, done: Callable[[ActionOutcome], None]) -> None: ...

    def cancel(self, request_id: str) -> None: ...

    def missing(self, capability: str) -> str:
        """ "" when the capability is available, else why not (for the plan's status)."""
        ...


@dataclass
class TaskView:
    """A running action of a plan, with why it runs (for the interaction state)."""

    plan: str
    request_id: str
    kind: str
    params: dict[str, Any]
    explanation: str
    started_at: float


@dataclass
class PlanView:
    """What ``status`` reports about one plan (running or finished)."""

    name: str
    state: str  # "running" | "succeeded" | "failed" | "stopped" | "idle" (never started)
    message: str = ""
    explanation: str = ""
    args: dict[str, Any] = field(default_factory=dict)
    marking: dict[str, int] = field(default_factory=dict)
    tasks: list[TaskView] = field(default_factory=list)
    started_at: float = 0.0
    ended_at: float = 0.0
    missing_capabilities: list[str] = field(default_factory=list)


class _PlanStates(Mapping[str, str]):
    """A live read-only view plan name -> state of the runs (the ``plans`` fact)."""

    def __init__(self, runs: Mapping[str, PlanRun]) -> None:
        self._runs = runs

    def __getitem__(self, name: str) -> str:
        return self._runs[name].state

    def __iter__(self) -> Iterator[str]:
        return iter(self._runs)

    def __len__(self) -> int:
        return len(self._runs)

    def __deepcopy__(self, memo: dict) -> dict[str, str]:
        return dict(self)


class _RunPort:
    """The ActionPort of one run: built-ins to the manager, behaviours to the BehaviourPort."""

    def __init__(self, manager: PlanManager) -> None:
        self._m = manager

    def start(self, request: ActionRequest) -> None:
        self._m._start_action(request)

    def cancel(self, request_id: str) -> None:
        self._m._cancel_action(request_id)


class PlanManager:
    """Owns the runs of a plan library (one run per plan name at a time)."""

    def __init__(self, library: Mapping[str, Net], behaviours: BehaviourPort) -> None:
        self.library = dict(library)
        self.runs: dict[str, PlanRun] = {}
        # the latest FINISHED_KEPT runs that ended, oldest first (for summaries)
        self.finished: deque[PlanView] = deque(maxlen=FINISHED_KEPT)
        self._behaviours = behaviours
        self._port = _RunPort(self)
        self._facts: dict[str, Any] = {}
        self._done: queue.SimpleQueue[tuple[str, str, ActionOutcome]] = queue.SimpleQueue()
        self._waits: dict[str, tuple[str, float]] = {}  # request id -> (plan, deadline)
        self._children: dict[str, tuple[str, str]] = {}  # child plan -> (parent plan, request id)
        self._outputs: list[tuple[str, str, Any]] = []
        self._now = 0.0
        self._started_plans = False
        self._states = _PlanStates(self.runs)  # live: a plan started in this step is seen at once

    # -- control ------------------------------------------------------------------------------
    def start(
        self, name: str, args: Mapping[str, Any] | None = None, now: float | None = None
    ) -> PlanRun:
        """Start plan ``name``; PlanError if unknown, already running or given bad arguments."""
        now = self._now if now is None else now
        if name not in self.library:
            raise PlanError(f"unknown plan {name!r}; plans: {', '.join(sorted(self.library))}")
        if name in self.runs and self.runs[name].state == RUNNING:
            raise PlanError(f"plan {name!r} is already running (stop it first)")
        run = PlanRun(self.library[name], dict(args or {}), now, self._port, self._facts)
        self.runs[name] = run
        self._started_plans = True
        return run

    def stop(self, name: str, now: float | None = None, reason: str = "stopped on request") -> bool:
        """Stop a running plan (its actions are cancelled). False if it was not running."""
        run = self.runs.get(name)
        if run is None or run.state != RUNNING:
            return False
        run.stop(self._now if now is None else now, reason)
        self._ended(run)
        return True

    def missing_capabilities(self, name: str) -> list[str]:
        """Why each capability the plan uses is unavailable ([] when all are there)."""
        caps = sorted(self.library[name].capabilities)
        return [m for m in (self._behaviours.missing(c) for c in caps) if m]

    def send(
        self, name: str, facts: Mapping[str, Any] | None = None, event: Event | None = None
    ) -> None:
        """Send knowledge and/or an event to one running plan."""
        run = self.runs.get(name)
        if run is None or run.state != RUNNING:
            raise PlanError(f"plan {name!r} is not running")
        if facts:
            run.update_knowledge(facts)
        if event:
            run.post_event(event)

    def post_event(self, event: Event) -> None:
        """An event for every running plan (social or dialogue event)."""
        for run in self.runs.values():
            run.post_event(event)

    def update_facts(self, facts: Mapping[str, Any]) -> None:
        """Shared facts (people, groups, dialogue, robot, places) for every knowledge base."""
        self._facts.update(facts)

    def deliver(self, plan: str, request_id: str, outcome: ActionOutcome) -> None:
        """Thread-safe: a behaviour ended (applied at the next step)."""
        self._done.put((plan, request_id, outcome))

    # -- execution ----------------------------------------------------------------------------
    def step(self, now: float) -> None:
        """Advance every running plan to quiescence at time ``now`` (s)."""
        self._now = now
        for rid, (plan, deadline) in list(self._waits.items()):
            if now >= deadline:
                del self._waits[rid]
                self.deliver(plan, rid, ActionOutcome("succeeded"))
        for _ in range(10):  # a step may start children, or actions that end at once
            self._started_plans = False
            while not self._done.empty():
                plan, rid, outcome = self._done.get()
                if plan in self.runs:
                    self.runs[plan].deliver(rid, outcome)
            for run in list(self.runs.values()):
                if run.state == RUNNING:
                    run.kb.update({**self._facts, "plans": self._states})
                    run.step(now)
                    self._outputs += [(run.net.name, k, v) for k, v in run.drain_outputs()]
                    if run.state != RUNNING:
                        self._ended(run)
            if self._done.empty() and not self._started_plans:
                break

    def drain_outputs(self) -> list[tuple[str, str, Any]]:
        """(plan, key, value) outputs emitted since the last call."""
        out, self._outputs = self._outputs, []
        return out

    # -- views --------------------------------------------------------------------------------
    def view(self, name: str) -> PlanView:
        if name not in self.library:
            raise PlanError(f"unknown plan {name!r}; plans: {', '.join(sorted(self.library))}")
        run = self.runs.get(name)
        if run is None:
            return PlanView(name, "idle", missing_capabilities=self.missing_capabilities(name))
        return _view(run, self.missing_capabilities(name))

    def views(self) -> list[PlanView]:
        return [self.view(n) for n in sorted(self.library)]

    def tasks(self) -> list[TaskView]:
        """Every running action of every running plan, with its explanation."""
        return [t for r in self.runs.values() if r.state == RUNNING for t in _view(r, []).tasks]

    # -- built-in actions and behaviour routing -------------------------------------------------
    def _start_action(self, request: ActionRequest) -> None:
        kind, p = request.kind, request.params
        if kind == "wait":
            try:
                duration = float(p["duration_s"])
            except (TypeError, ValueError):
                self.deliver(
                    request.plan,
                    request.request_id,
                    ActionOutcome("invalid", f"duration_s {p['duration_s']!r} is not a number"),
                )
                return
            self._waits[request.request_id] = (request.plan, self._now + duration)
        elif kind == "start_plan":
            self._start_child(request)
        elif kind == "stop_plan":
            self.stop(str(p["plan"]), reason=f"stopped by {request.plan}")
            self.deliver(request.plan, request.request_id, ActionOutcome("succeeded"))
        elif kind in ACTION_KINDS:
            missing = self._behaviours.missing(ACTION_KINDS[kind].capability)
            if missing:
                self.deliver(
                    request.plan, request.request_id, ActionOutcome("unavailable", missing)
                )
                return
            self._behaviours.start(
                request, lambda outcome, r=request: self.deliver(r.plan, r.request_id, outcome)
            )

    def _start_child(self, request: ActionRequest) -> None:
        p = request.params
        child, args = str(p["plan"]), p.get("args") or {}
        try:
            if not isinstance(args, Mapping):
                raise PlanError(f"args {args!r} is not a mapping")
            self.start(child, args)
        except PlanError as err:
            self.deliver(request.plan, request.request_id, ActionOutcome("invalid", str(err)))
            return
        if p.get("wait", False):
            self._children[child] = (request.plan, request.request_id)
        else:
            self.deliver(
                request.plan, request.request_id, ActionOutcome("succeeded", f"started {child}")
            )

    def _cancel_action(self, request_id: str) -> None:
        self._waits.pop(request_id, None)
        for child, (_, rid) in list(self._children.items()):
            if rid == request_id:
                del self._children[child]
                self.stop(child, reason="its parent cancelled it")
                return
        self._behaviours.cancel(request_id)

    def _ended(self, run: PlanRun) -> None:
        self.finished.append(_view(run, []))
        parent = self._children.pop(run.net.name, None)
        if parent:
            outcome = {SUCCEEDED: "succeeded", FAILED: "failed", STOPPED: "preempted"}[run.state]
            self.deliver(
                parent[0], parent[1], ActionOutcome(outcome, f"{run.net.name}: {run.message}")
            )


def _view(run: PlanRun, missing: list[str]) -> PlanView:
    tasks = [
        TaskView(run.net.name, rid, ra.request.kind, dict(ra.request.params),
                 ra.request.explanation, ra.started_at)
        for rid, ra in run.running.items()
    ]  # fmt: skip
    return PlanView(
        name=run.net.name,
        state=run.state,
        message=run.message,
        explanation=run.explanation,
        args=dict(run.args),
        marking={p: n for p, n in run.marking.items() if n},
        tasks=tasks,
        started_at=run.started_at,
        ended_at=run.ended_at or 0.0,
        missing_capabilities=missing,
    )
