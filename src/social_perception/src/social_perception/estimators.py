"""The interaction manager's learned estimators, deciding from the nodes' latest outputs (ROS-free).

The perception nodes publish per person what their networks say; the social state node (intent,
engagement) and the dialogue node (addressee) decide from the latest of it, within
``stale_after_s``. `LatestOutputs` holds the latest output per person with the time it came; the
ROS adapter (`ros_estimators`) fills it from the topics. Each estimator implements the manager's
protocol (``interaction_manager.social.IntentEstimator`` / ``EngagementEstimator``: ``update(t,
facts)``, ``forget(pid)``; the dialogue's ``estimate(speaker, text, scene)``), and says in its
reason what the model said, or that it said nothing recent:

- `LearnedIntent`: wants to interact once the willingness network has said ``greet`` with at
  least ``greet_min_p`` for ``greet_hold_s`` on end (as the geometric estimator holds its
  conditions: one frame's greet, as when someone walks up behind a person, is not enough);
  released ``release_s`` after it last did; stale or missing: does not want to, "no learned
  willingness for p3 in 1.0 s";
- `LearnedEngagement`: the engagement network's value and REP-155 level; stale: ``unknown``, 0;
- `LearnedAddressee`: a text naming the robot -> ``robot`` (the network does not read text);
  else ``robot``, or the nearest person on the speaker's ``left`` / ``right`` as the robot sees
  them (the classes of the training labels); stale or no one there: the geometric estimate.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any, Generic, TypeVar

from .config import dataclass_from_mapping

T = TypeVar("T")
# the nodes' output topics, under <hri_ns>/persons/<id>/ (``config/estimators.yaml``): the one
# source of their names, which the perception nodes publish on, the ROS adapter and the
# monitor read (``ros_estimators.read_topics``)
TOPICS = {"hri_ns": "/humans", "willingness_topic": "willingness",
          "engagement_value_topic": "engagement_value",
          "engagement_level_topic": "learned/engagement_status", "addressee_topic": "addressee"}


def check_topics(topics: Mapping[str, Any]) -> dict[str, str]:
    """``topics`` (``TOPICS``' keys) checked: ``hri_ns`` absolute, each ``*_topic`` a non-empty
    name relative to the person's namespace; else a ValueError naming the key."""
    out = {k: topics.get(k, v) for k, v in TOPICS.items()}
    for key, value in out.items():
        if not isinstance(value, str) or not value.strip("/") or (
                value.startswith("/") != (key == "hri_ns")):
            want = "an absolute namespace" if key == "hri_ns" else (
                "a name relative to /humans/persons/<id>/")
            raise ValueError(f"learned_estimators.{key}: {value!r} must be {want}")
    return out


def person_topic(topics: Mapping[str, str], pid: str, key: str) -> str:
    """Person ``pid``'s topic ``key`` of ``TOPICS`` (``willingness_topic``, ...), absolute."""
    return f"{topics['hri_ns'].rstrip('/')}/persons/{pid}/{topics[key]}"


@dataclass(frozen=True)
class LearnedConfig:
    """The learned estimators' tunables (``config/estimators.yaml``)."""

    stale_after_s: float = 1.0   # an output older than this is not used (s)
    greet_min_p: float = 0.5     # intent: ``greet`` with this probability or more: wants to
    greet_hold_s: float = 1.5    # intent: ... once greet held this long on end (s)
    release_s: float = 2.0       # intent: wants no longer this long after the last greet (s)
    max_people: int = 50         # outputs kept at most (the oldest dropped)

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"learned_estimators.{f.name}: {v!r} must be a finite number")
        if self.stale_after_s <= 0 or self.release_s < 0 or self.greet_hold_s < 0:
            raise ValueError(f"learned_estimators: stale_after_s {self.stale_after_s} must be > 0,"
                             f" release_s {self.release_s} and greet_hold_s {self.greet_hold_s}"
                             f" >= 0")
        if not 0.0 <= self.greet_min_p <= 1.0:
            raise ValueError(f"learned_estimators.greet_min_p: {self.greet_min_p} not in [0, 1]")
        if not isinstance(self.max_people, int) or self.max_people < 1:
            raise ValueError(f"learned_estimators.max_people: {self.max_people!r} must be >= 1")

    @classmethod
    def from_dict(cls, d: Mapping[str, Any] | None) -> LearnedConfig:
        return dataclass_from_mapping(cls, "learned_estimators", d)


class LatestOutputs(Generic[T]):
    """The latest output per person and when it came (s); bounded (the oldest dropped).
    Locked: subscribers' threads put, the estimator's reads."""

    def __init__(self, max_people: int = 50) -> None:
        self.max_people = max_people
        self._latest: dict[str, tuple[float, T]] = {}
        self._lock = threading.Lock()

    def put(self, pid: str, t: float, value: T) -> None:
        with self._lock:
            self._latest.pop(pid, None)
            self._latest[pid] = (t, value)
            while len(self._latest) > self.max_people:
                self._latest.pop(next(iter(self._latest)))

    def fresh(self, pid: str, t: float, max_age_s: float) -> T | None:
        """The value if it came within ``max_age_s`` of ``t`` (a future one counts as now)."""
        with self._lock:
            got = self._latest.get(pid)
        if got is None or t - got[0] > max_age_s:
            return None
        return got[1]

    def forget(self, pid: str) -> None:
        with self._lock:
            self._latest.pop(pid, None)


@dataclass(frozen=True)
class WillingnessOutput:
    action: str
    probabilities: tuple[float, ...]  # (wait, look, greet)


@dataclass(frozen=True)
class EngagementOutput:
    value: float
    level: str  # interaction_manager.social.ENGAGEMENT_NAMES


@dataclass(frozen=True)
class AddresseeOutput:
    addressee: str  # robot | left | right
    probabilities: tuple[float, ...]


class LearnedIntent:
    """Wants to interact from the willingness network (see the module docstring)."""

    def __init__(self, config: LearnedConfig, outputs: LatestOutputs[WillingnessOutput]) -> None:
        self.c, self.outputs = config, outputs
        self._greet_since: dict[str, float] = {}  # pid -> when the current run of greets began
        self._last_greet: dict[str, float] = {}  # pid -> the last greet while wanting

    def update(self, t: float, facts: Any) -> tuple[bool, str]:
        pid = facts.id
        out = self.outputs.fresh(pid, t, self.c.stale_after_s)
        if out is None:
            self.forget_state(pid)
            return False, f"no learned willingness for {pid} in {self.c.stale_after_s:g} s"
        p = dict(zip(("wait", "look", "greet"), out.probabilities, strict=False))
        said = f"learned willingness: {out.action} (p={p.get(out.action, math.nan):.2f})"
        if out.action == "greet" and p.get("greet", 0.0) >= self.c.greet_min_p:
            since = self._greet_since.setdefault(pid, t)
            if pid in self._last_greet or t - since >= self.c.greet_hold_s:
                self._last_greet[pid] = t
                return True, said
            return False, f"{said} for {t - since:.1f} s"
        self._greet_since.pop(pid, None)
        last = self._last_greet.get(pid)
        if last is not None and t - last < self.c.release_s:
            return True, f"{said}; greet {t - last:.1f} s ago"
        self._last_greet.pop(pid, None)
        return False, said

    def forget_state(self, pid: str) -> None:
        self._greet_since.pop(pid, None)
        self._last_greet.pop(pid, None)

    def forget(self, pid: str) -> None:
        self.forget_state(pid)
        self.outputs.forget(pid)


class LearnedEngagement:
    """The engagement network's value and level (see the module docstring)."""

    def __init__(self, config: LearnedConfig, outputs: LatestOutputs[EngagementOutput]) -> None:
        self.c, self.outputs = config, outputs

    def update(self, t: float, facts: Any) -> tuple[str, float]:
        out = self.outputs.fresh(facts.id, t, self.c.stale_after_s)
        if out is None or not math.isfinite(out.value):
            return "unknown", 0.0
        return out.level, min(1.0, max(0.0, out.value))

    def forget(self, pid: str) -> None:
        self.outputs.forget(pid)


def bearing(robot: Any, x: float, y: float) -> float:
    """Direction of (x, y) in the robot's frame (rad, counter-clockwise, 0 ahead)."""
    return math.remainder(math.atan2(y - robot.y, x - robot.x) - robot.yaw, 2 * math.pi)


def beside(side: str, speaker: str, scene: Any, max_distance_m: float) -> str:
    """The person nearest ``speaker`` on their ``side`` ("left": a greater bearing, as the
    training labels' `labels.side_of`) from the robot's view; "" when none or unknown."""
    me, robot = scene.people.get(speaker), scene.robot
    if me is None or robot is None:
        return ""
    mine = bearing(robot, me.x, me.y)
    best, best_d = "", max_distance_m
    for pid, pose in scene.people.items():
        if pid == speaker or not all(math.isfinite(v) for v in (pose.x, pose.y)):
            continue
        diff = math.remainder(bearing(robot, pose.x, pose.y) - mine, 2 * math.pi)
        d = math.hypot(pose.x - me.x, pose.y - me.y)
        if (diff > 0) == (side == "left") and d <= best_d:
            best, best_d = pid, d
    return best


class LearnedAddressee:
    """Whom a speaker addresses, from the addressee network (see the module docstring).

    Args:
        tracking: the dialogue's ``TrackingParams`` (robot names, ``max_distance_m``).
        geometric: ``estimate(speaker, text, scene, tracking)``, the fallback.
    """

    def __init__(self, config: LearnedConfig, outputs: LatestOutputs[AddresseeOutput],
                 tracking: Any, geometric: Any, names_robot: Any, clock: Any) -> None:
        self.c, self.outputs, self.tracking = config, outputs, tracking
        self._geometric, self._names_robot, self._clock = geometric, names_robot, clock
        self.last_reason = ""

    def estimate(self, speaker: str, text: str, scene: Any) -> str:
        if self._names_robot(text, self.tracking):
            self.last_reason = "the text names the robot"
            return "robot"
        out = self.outputs.fresh(speaker, self._clock(), self.c.stale_after_s)
        if out is not None:
            who = "robot" if out.addressee == "robot" else beside(
                out.addressee, speaker, scene, self.tracking.max_distance_m)
            if who:
                p = max(out.probabilities) if out.probabilities else math.nan
                self.last_reason = f"learned addressee: {out.addressee} (p={p:.2f}) -> {who}"
                return who
            self.last_reason = f"learned addressee: {out.addressee}, but no one there"
        else:
            self.last_reason = (f"no learned addressee for {speaker} in "
                                f"{self.c.stale_after_s:g} s")
        return self._geometric(speaker, text, scene, self.tracking)
