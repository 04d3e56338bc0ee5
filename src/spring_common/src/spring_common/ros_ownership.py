"""One node's side of the robot's part ownership: its claim out, everyone's claims in.

Each node that commands a part of the robot makes one :class:`PartClaims` with its role (a role
of ``/robot/ownership``) and asks it before each command (``may_command("head")``). It publishes
its own claim on the latched ``/robot/claims`` whenever it changes, renews a claim that holds
parts every second, and follows every other role's claim; ``on_change`` is called (from a ROS
thread) when the owners may have changed, so that a node yields or takes a part back on the
event itself, not on a timer. The rules are those of :mod:`spring_common.ownership`.

Example::

    claims = PartClaims("gesture")
    claims.claim(["head", "arm_left"], "gesture 'nod'")
    claims.wait_for_handover(["head"])   # the gaze nodes have yielded the head (or timeout)
    ...                                  # play the motion
    claims.release()
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence

import rospy

from spring_common.ownership import Claim, ClaimTable, Owner, OwnershipConfig
from spring_nvb_msgs.msg import PartClaim

RENEW_PERIOD_S = 1.0


def load_ownership(namespace: str = "/robot/ownership") -> OwnershipConfig:
    return OwnershipConfig.from_params(rospy.get_param(namespace, {}))


def claim_of(msg: PartClaim) -> Claim:
    return Claim(msg.role, msg.node, tuple(msg.parts), tuple(msg.yielded), msg.activity)


class ClaimsListener:
    """Follows /robot/claims into a :class:`ClaimTable` (the monitor uses it alone)."""

    def __init__(self, config: OwnershipConfig | None = None,
                 on_change: Callable[[], None] | None = None) -> None:
        self.config = config or load_ownership()
        self.table = ClaimTable(self.config)
        self._on_change = on_change
        self._cv = threading.Condition()
        self._sub = rospy.Subscriber(self.config.claims_topic, PartClaim, self._on_claim,
                                     queue_size=50)

    def _on_claim(self, msg: PartClaim) -> None:
        self._store(claim_of(msg))

    def _store(self, claim: Claim) -> None:
        with self._cv:
            changed = self.table.update(claim, rospy.get_time())
            self._cv.notify_all()
        if changed and self._on_change is not None:
            self._on_change()

    def owners(self) -> list[Owner]:
        with self._cv:
            self.table.expire(rospy.get_time())
            return self.table.owners()

    def claims(self) -> list[Claim]:
        with self._cv:
            self.table.expire(rospy.get_time())
            return sorted(self.table.claims.values(), key=lambda c: c.role)


class PartClaims(ClaimsListener):
    """A role's claim on the robot's parts, and the claims of the others (see module doc)."""

    def __init__(self, role: str, config: OwnershipConfig | None = None,
                 on_change: Callable[[], None] | None = None) -> None:
        super().__init__(config, on_change)
        self.role = role
        self.node = rospy.get_name()
        self._mine = Claim(role, self.node)
        self._pub = rospy.Publisher(self.config.claims_topic, PartClaim, queue_size=10,
                                    latch=True)
        self._publish(self._mine)
        self._timer = rospy.Timer(rospy.Duration(RENEW_PERIOD_S), self._renew)

    # -- this role's claim ----------------------------------------------------------------------
    def claim(self, parts: Sequence[str], activity: str = "",
              yielded: Sequence[str] = ()) -> None:
        """Command ``parts`` from now on (and say which ones were yielded); publishes on change."""
        claim = Claim(self.role, self.node, tuple(parts), tuple(yielded), activity)
        with self._cv:
            if claim == self._mine:
                return
            self._mine = claim
        self._publish(claim)

    def release(self) -> None:
        self.claim(())

    @property
    def mine(self) -> Claim:
        with self._cv:
            return self._mine

    def _publish(self, claim: Claim) -> None:
        msg = PartClaim(role=claim.role, node=claim.node, parts=list(claim.parts),
                        yielded=list(claim.yielded), activity=claim.activity)
        msg.header.stamp = rospy.Time.now()
        self._store(claim)  # seen at once here, before the topic brings it back
        self._pub.publish(msg)

    def _renew(self, _event: object) -> None:
        mine = self.mine
        if mine.parts and not rospy.is_shutdown():
            self._publish(mine)

    def _on_claim(self, msg: PartClaim) -> None:
        if msg.role != self.role:  # our own comes back through the topic: already stored
            self._store(claim_of(msg))

    # -- the others' ------------------------------------------------------------------------------
    def may_command(self, part: str) -> bool:
        with self._cv:
            self.table.expire(rospy.get_time())
            return self.table.may_command(self.role, part)

    def held_by(self, part: str) -> str:
        """Why this role may not command ``part`` now ("" when it may)."""
        with self._cv:
            self.table.expire(rospy.get_time())
            return self.table.held_by(self.role, part)

    def wait_for_handover(self, parts: Sequence[str], timeout_s: float | None = None) -> list[str]:
        """Wait until every role below this one has yielded ``parts`` (their claims say so);
        returns the roles that had not when ``timeout_s`` (default handover_timeout_s) ran out."""
        timeout_s = self.config.handover_timeout_s if timeout_s is None else timeout_s
        deadline = rospy.get_time() + timeout_s
        with self._cv:
            while True:
                self.table.expire(rospy.get_time())
                left = self.table.unyielded_below(self.role, parts)
                remaining = deadline - rospy.get_time()
                if not left or remaining <= 0 or rospy.is_shutdown():
                    return left
                self._cv.wait(min(remaining, 0.05))
