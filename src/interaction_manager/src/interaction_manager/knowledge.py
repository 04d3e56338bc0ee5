"""A plan's knowledge base: its arguments, its own facts, views of the social and dialogue state.

Each running plan has one. The manager writes the *reserved* keys (the social state, the dialogue
state, the status of every plan, the world's places, the time); the plan's transitions write
their own keys (``set:``); guards and templates read all of them, directly (``target``,
``dialogue.last_intent``) or through the functions below (``distance(target) < 2.5``).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Mapping
from typing import Any

#: Keys the manager keeps up to date in every knowledge base (plans may read, not write, them).
RESERVED_KEYS: dict[str, Any] = {
    "people": {},  # person id -> facts (see interaction_manager.social.PersonFacts.as_dict)
    "groups": {},  # group id -> list of member ids
    # dialogue facts (interaction_manager.dialogue.DialogueTracker): active, conversations,
    # last_intent, last_speaker, last_text, last_addressee, entities, topics, next_turn, history
    "dialogue": {},
    "robot": {},  # {"x", "y", "theta"} in map (m, rad)
    "places": {},  # named places of the world: name -> [x, y, theta]
    "plans": {},  # plan name -> status ("running", "succeeded", "failed", "stopped")
    "now": 0.0,  # time (s) of the latest step
    "event": {},  # the event being handled (name + payload), {} outside event handling
    # goals of other clients and the hold they put on new interactions (interaction_manager.
    # external): autonomous, held, remaining_s (-1 while they run), reason, external_goals
    "autonomy": {"autonomous": True, "held": False, "remaining_s": 0.0, "reason": "",
                 "external_goals": []},
}


HALF_TURN_RAD = 3.1416  # `turn_round_yaw` where it is not known on which side someone was
SIDE_TURN_RAD = 3.0  # ... and where it is: less than half a turn, so it goes that way


class KnowledgeBase:
    """A dict of facts with the guard functions bound to it."""

    def __init__(self, initial: Mapping[str, Any] | None = None) -> None:
        self._facts: dict[str, Any] = copy.deepcopy(RESERVED_KEYS)
        self._facts.update(copy.deepcopy(dict(initial or {})))
        self._gone_at: dict[str, list[float]] = {}  # pid -> [x, y] where last seen, once gone

    def __getitem__(self, key: str) -> Any:
        return self._facts[key]

    def get(self, key: str, default: Any = None) -> Any:
        return self._facts.get(key, default)

    def update(self, facts: Mapping[str, Any]) -> None:
        """Merge ``facts`` (top-level keys replaced). People who drop out of ``people`` leave
        their last position behind, for `position`."""
        if "people" in facts:
            for pid in set(self._facts["people"]) - set(facts["people"]):
                if xy := self._position(pid):
                    self._gone_at[pid] = xy
            for pid in facts["people"]:
                self._gone_at.pop(pid, None)
        self._facts.update(facts)

    def snapshot(self) -> dict[str, Any]:
        """A deep copy of every fact (for status messages and tests)."""
        return copy.deepcopy(self._facts)

    @property
    def env(self) -> Mapping[str, Any]:
        """The names guards and templates read."""
        return self._facts

    def person(self, pid: Any) -> Mapping[str, Any]:
        return self._facts["people"].get(str(pid), {}) if pid else {}

    def _position(self, pid: Any) -> list[float]:
        """[x, y] in map where the person was last seen (also once gone from ``people``), []
        if unknown."""
        p = self.person(pid)
        xy = [p.get("x"), p.get("y")]
        if all(isinstance(v, (int, float)) for v in xy):
            return [float(v) for v in xy]
        return list(self._gone_at.get(str(pid), []))

    def _distance(self, pid: Any) -> float:
        """The person's distance from the robot (m); inf when not tracked."""
        return float(self.person(pid).get("distance", math.inf))

    def _whereabouts(self, pid: Any) -> str:
        """The person's distance for a sentence: "3.4 m away", or "out of sight" where the
        distance is unknown (not tracked: `distance` is inf)."""
        d = self._distance(pid)
        return f"{d:.1f} m away" if math.isfinite(d) else "out of sight"

    def _turn_round_yaw(self, pid: Any) -> float:
        """The turn (rad, in the robot's frame) that looks round for a person: nearly half a
        turn on the side where they were last seen (left +, right -), a half turn where that is
        unknown. An exact half turn went either way: in the demo the robot turned away from p4,
        who stood beside it on the other side."""
        xy, robot = self._position(pid), self._facts.get("robot", {})
        pose = [robot.get(k) for k in ("x", "y", "theta")]
        if not xy or not all(isinstance(v, (int, float)) for v in pose):
            return HALF_TURN_RAD
        bearing = math.atan2(xy[1] - pose[1], xy[0] - pose[0]) - pose[2]
        return math.copysign(SIDE_TURN_RAD, math.sin(bearing) or 1.0)

    def functions(self) -> dict[str, Callable[..., Any]]:
        """The guard functions, bound to this knowledge base."""
        return {
            "present": lambda pid: bool(self.person(pid).get("present", False)),
            "distance": self._distance,
            "whereabouts": self._whereabouts,
            "position": self._position,
            "turn_round_yaw": self._turn_round_yaw,
            "wants_to_interact": lambda pid: bool(self.person(pid).get("wants_to_interact")),
            "engagement": lambda pid: str(self.person(pid).get("engagement", "unknown")),
            "engaged": lambda pid: self.person(pid).get("engagement") == "engaged",
            "facing": lambda pid: bool(self.person(pid).get("facing", False)),
            "speaking": lambda pid: bool(self.person(pid).get("speaking", False)),
            "group_of": lambda pid: str(self.person(pid).get("group", "")),
            "members": lambda gid: list(self._facts["groups"].get(str(gid), [])),
            "plan_running": lambda name: self._facts["plans"].get(str(name)) == "running",
            "any_plan_running": lambda *names: any(
                self._facts["plans"].get(str(n)) == "running" for n in names
            ),
            "external_hold": lambda: bool(self._facts["autonomy"].get("held", False)),
            "why": lambda pid: str(self.person(pid).get("reason", "")),
            "place": lambda name: list(self._facts["places"].get(str(name), [])),
            "words": lambda name: str(name).replace("_", " "),
            "len": len,
            "abs": abs,
            "min": min,
            "max": max,
        }


#: The names of the guard functions (checked at plan load).
FUNCTION_NAMES: frozenset[str] = frozenset(KnowledgeBase().functions())
