"""Who commands each part of the robot: claims, priorities and the resulting owners (ROS-free).

Several nodes can command the same part (the head: the gesture server, the LookAt server, the
gaze manager). Each publishes a :class:`Claim` of the parts it commands now on a latched topic;
``/robot/ownership`` (``spring_bringup/config/robot/ownership.yaml``) ranks the roles per part.
A role may command a part only while no role ranked above it claims that part: it then yields
the part (and says so in its own claim) and takes it back when that claim ends. This is PAL's
head manager model (play_motion switches it off while a motion uses the head), made explicit.

Example::

    config = OwnershipConfig.from_params({"parts": {"head": ["gesture", "gaze_manager"]}})
    table = ClaimTable(config)
    table.update(Claim("gaze_manager", "/gaze_manager", ("head",)))
    table.update(Claim("gesture", "/gesture_server", ("head",), activity="gesture 'nod'"))
    table.may_command("gaze_manager", "head")   # False: the gesture holds it
    table.owner("head").role                    # 'gesture'
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

PARTS = ("head", "eyes", "arm_left", "arm_right", "base")


@dataclass(frozen=True)
class OwnershipConfig:
    """/robot/ownership: the roles that may command each part, highest priority first."""

    parts: Mapping[str, tuple[str, ...]]
    claims_topic: str = "/robot/claims"
    handover_timeout_s: float = 1.0
    claim_expiry_s: float = 3.0

    def __post_init__(self) -> None:
        for part, roles in self.parts.items():
            if part not in PARTS:
                raise ValueError(f"/robot/ownership/parts: unknown part {part!r}; parts: "
                                 f"{', '.join(PARTS)}")
            if not roles or len(set(roles)) != len(roles):
                raise ValueError(f"/robot/ownership/parts/{part}: {list(roles)!r} must list "
                                 "at least one role, each once")
        for name in ("handover_timeout_s", "claim_expiry_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"/robot/ownership/{name}: {value!r} must be a finite number > 0")

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> OwnershipConfig:
        parts = params.get("parts")
        if not isinstance(parts, Mapping) or not parts:
            raise ValueError("/robot/ownership/parts is missing: load "
                             "spring_bringup/config/robot/ownership.yaml (robot.launch does)")
        return cls(parts={str(k): tuple(str(r) for r in v) for k, v in parts.items()},
                   claims_topic=str(params.get("claims_topic", "/robot/claims")),
                   handover_timeout_s=float(params.get("handover_timeout_s", 1.0)),
                   claim_expiry_s=float(params.get("claim_expiry_s", 3.0)))

    def rank(self, role: str, part: str) -> int:
        """0 for the highest priority; a role not listed for the part ranks below all others."""
        roles = self.parts.get(part, ())
        return roles.index(role) if role in roles else len(roles)


@dataclass(frozen=True)
class Claim:
    """What one role commands now (``parts``), and what it left to a higher role (``yielded``)."""

    role: str
    node: str = ""
    parts: tuple[str, ...] = ()
    yielded: tuple[str, ...] = ()
    activity: str = ""


@dataclass(frozen=True)
class Owner:
    """Who commands a part now; ``waiting``: roles that yielded it and take it back afterwards."""

    part: str
    role: str = ""
    node: str = ""
    activity: str = ""
    waiting: tuple[str, ...] = ()

    def describe(self) -> str:
        if not self.role:
            return f"{self.part}: free"
        what = f" ({self.activity})" if self.activity else ""
        return f"{self.part} held by {self.role} [{self.node}]{what}"


@dataclass
class ClaimTable:
    """The latest claim of every role, and the owners they make.

    A claim that holds parts is renewed by its node every second; one older than
    ``claim_expiry_s`` at ``expire(now)`` is dropped, so that a node that died holding the head
    does not keep the others off it."""

    config: OwnershipConfig
    claims: dict[str, Claim] = field(default_factory=dict)
    received_s: dict[str, float] = field(default_factory=dict)

    def update(self, claim: Claim, now_s: float = 0.0) -> bool:
        """Store a role's latest claim (received at ``now_s``); True if it changed anything."""
        changed = self.claims.get(claim.role) != claim
        self.claims[claim.role] = claim
        self.received_s[claim.role] = now_s
        return changed

    def expire(self, now_s: float) -> list[str]:
        """Drop the claims holding parts that were not renewed in time; the roles dropped."""
        old = [r for r, c in self.claims.items()
               if c.parts and now_s - self.received_s.get(r, now_s) > self.config.claim_expiry_s]
        for role in old:
            del self.claims[role]
        return old

    def higher_claim(self, role: str, part: str) -> Claim | None:
        """The claim of the highest-ranked role above ``role`` that holds ``part``, if any."""
        mine = self.config.rank(role, part)
        above = [c for c in self.claims.values()
                 if part in c.parts and self.config.rank(c.role, part) < mine]
        return min(above, key=lambda c: self.config.rank(c.role, part), default=None)

    def may_command(self, role: str, part: str) -> bool:
        return self.higher_claim(role, part) is None

    def unyielded_below(self, role: str, parts: Iterable[str]) -> list[str]:
        """Roles ranked below ``role`` that still command one of ``parts`` (not yet yielded)."""
        out = []
        for part in parts:
            mine = self.config.rank(role, part)
            out += [c.role for c in self.claims.values()
                    if part in c.parts and self.config.rank(c.role, part) > mine]
        return sorted(set(out))

    def owner(self, part: str) -> Owner:
        holders = [c for c in self.claims.values() if part in c.parts]
        waiting = tuple(sorted(c.role for c in self.claims.values() if part in c.yielded))
        if not holders:
            return Owner(part, waiting=waiting)
        top = min(holders, key=lambda c: self.config.rank(c.role, part))
        return Owner(part, top.role, top.node, top.activity, waiting)

    def owners(self, parts: Sequence[str] | None = None) -> list[Owner]:
        return [self.owner(p) for p in (parts or list(self.config.parts))]

    def held_by(self, role: str, part: str) -> str:
        """Why ``role`` may not command ``part`` now ("" when it may), for feedback and logs."""
        claim = self.higher_claim(role, part)
        if claim is None:
            return ""
        what = f": {claim.activity}" if claim.activity else ""
        return f"{part} held by {claim.role} ({claim.node}{what})"
