"""Stub action outcomes for tests and dry runs: a behaviour port whose outcomes the caller sets."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from interaction_manager.actions import ActionOutcome, ActionRequest

#: The shipped plans (``plans/`` of the package).
PLANS_DIR = Path(__file__).resolve().parents[2] / "plans"


class StubBehaviours:
    """Records requests; ``finish(kind, outcome)`` ends the oldest running one of that kind.

    ``auto``: kind -> outcome delivered at once (e.g. {"say": "succeeded"}); ``absent``: the
    capabilities reported missing.
    """

    def __init__(self, auto: dict[str, str] | None = None, absent: set[str] | None = None) -> None:
        self.auto = auto or {}
        self.absent = absent or set()
        self.started: list[ActionRequest] = []
        self.cancelled: list[str] = []
        self.running: dict[str, tuple[ActionRequest, Callable[[ActionOutcome], None]]] = {}

    def start(self, request: ActionRequest, done: Callable[[ActionOutcome], None]) -> None:
        self.started.append(request)
        if request.kind in self.auto:
            done(ActionOutcome(self.auto[request.kind], "stub"))
        else:
            self.running[request.request_id] = (request, done)

    def cancel(self, request_id: str) -> None:
        self.cancelled.append(request_id)
        entry = self.running.pop(request_id, None)
        if entry:
            entry[1](ActionOutcome("preempted", "cancelled"))

    def missing(self, capability: str) -> str:
        return f"capability {capability} is not running" if capability in self.absent else ""

    def kinds(self) -> list[str]:
        return [r.kind for r in self.started]

    def running_kinds(self) -> list[str]:
        return [r.kind for r, _ in self.running.values()]

    def finish(self, kind: str, outcome: str = "succeeded", message: str = "") -> ActionRequest:
        for rid, (request, done) in list(self.running.items()):
            if request.kind == kind:
                del self.running[rid]
                done(ActionOutcome(outcome, message))
                return request
        raise AssertionError(f"no running {kind}; running: {self.running_kinds()}")


class StubPort:
    """An ActionPort for a single PlanRun: records starts and cancels."""

    def __init__(self) -> None:
        self.started: list[ActionRequest] = []
        self.cancelled: list[str] = []

    def start(self, request: ActionRequest) -> None:
        self.started.append(request)

    def cancel(self, request_id: str) -> None:
        self.cancelled.append(request_id)
