"""The planner and conversation sections, from plain data (the adapter converts the messages).

Inputs mirror spring_nvb_msgs: PlanStatus (as a dict with the message's field names, times in
seconds), ListPlans' per-plan argument strings ("target (required), greeting=Hello"),
InteractionState (summary and tasks), DialogueState conversations and RobotSpeech.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from interaction_manager.monitor.views import push_newest

_ARG_RE = re.compile(
    r"([A-Za-z_]\w*)(?: \(required\)|=(.*?))(?=, [A-Za-z_]\w*(?:=| \(required\))|$)"
)


def parse_argument_spec(text: str) -> dict[str, str | None]:
    """ListPlans' argument string as {name: default, required ones: None}.

    >>> parse_argument_spec("target (required), greeting=Hello, I am ARI, timeout_s=60.0")
    {'target': None, 'greeting': 'Hello, I am ARI', 'timeout_s': '60.0'}
    """
    text = text.strip()
    return {m.group(1): m.group(2) for m in _ARG_RE.finditer(text)} if text else {}


def parse_pairs(pairs: Iterable[str]) -> dict[str, str]:
    """["key=value", ...] as a dict (a pair without '=' keeps an empty value)."""
    out = {}
    for p in pairs:
        k, _, v = p.partition("=")
        out[k] = v
    return out


def plan_view(status: Mapping[str, Any], places: Sequence[str] = ()) -> dict[str, Any]:
    """One running plan: its arguments, marking (place -> tokens), tasks and explanation;
    ``places`` (all of the net's places, in order) lets the page show the empty ones too."""
    marking = {p: int(n) for p, n in zip(status["marked_places"], status["tokens"], strict=False)}
    return {
        "name": status["name"],
        "state": status["state"],
        "message": status["message"],
        "explanation": status["explanation"],
        "args": parse_pairs(status["arguments"]),
        "marking": marking,
        "places": list(places) + [p for p in marking if p not in places],
        "tasks": [
            {"kind": t["kind"], "target": t["target"], "explanation": t["explanation"]}
            for t in status["tasks"]
        ],
        "started": round(status["started"], 3),
    }


def planner_view(
    statuses: Sequence[Mapping[str, Any]],
    specs: Mapping[str, Mapping[str, Any]],
    places: Mapping[str, Sequence[str]],
    explanations: list[dict[str, Any]],
    connected: bool,
) -> dict[str, Any]:
    """Available plans (every plan, with its arguments from ``specs``, None while unknown) and
    the running ones; ``explanations`` newest first."""
    available = []
    for s in sorted(statuses, key=lambda s: s["name"]):
        spec = specs.get(s["name"])
        available.append(
            {
                "name": s["name"],
                "description": s["description"],
                "arguments": None if spec is None else dict(spec),
                "state": s["state"],
                "missing_capabilities": list(s["missing_capabilities"]),
            }
        )
    running = [plan_view(s, places.get(s["name"], ())) for s in statuses if s["state"] == "running"]
    return {
        "connected": connected,
        "available": available,
        "running": sorted(running, key=lambda p: p["name"]),
        "explanations": explanations,
    }


class ExplanationLog:
    """Interaction-state explanations, newest first: a line each time the summary changes and
    for each new task (by request id)."""

    def __init__(self, keep: int) -> None:
        self.keep = keep
        self.items: list[dict[str, Any]] = []
        self._summary = ""
        self._tasks: set[str] = set()

    def add(self, t: float, summary: str, tasks: Iterable[Mapping[str, Any]]) -> bool:
        """Records what is new in one InteractionState; True if anything was."""
        changed = False
        current = set()
        for task in tasks:
            current.add(task["request_id"])
            if task["request_id"] not in self._tasks and task["explanation"]:
                self._push(t, task["plan"], f"{task['kind']}: {task['explanation']}")
                changed = True
        self._tasks = current
        if summary and summary != self._summary:
            plan, sep, rest = summary.partition(": ")
            self._push(t, plan if sep else "", rest if sep else summary)
            changed = True
        self._summary = summary
        return changed

    def _push(self, t: float, plan: str, text: str) -> None:
        self.items = push_newest(
            self.items, {"time": round(t, 3), "plan": plan, "text": text}, self.keep
        )


def conversation_view(conversations: Sequence[Mapping[str, Any]], keep: int) -> list[dict]:
    """Active conversations with their participants and last ``keep`` utterances, newest first."""
    out = []
    for c in conversations:
        if not c["active"]:
            continue
        utterances = [
            {
                "time": round(u["stamp"], 3),
                "speaker": u["speaker"],
                "text": u["text"],
                "intent": u["intent"],
            }
            for u in c["utterances"]
        ][-keep:]
        out.append(
            {"id": c["id"], "participants": list(c["participants"]), "utterances": utterances[::-1]}
        )
    return out
