"""Part ownership: priorities, yielding, hand-over and expiry of claims."""

import pytest
from spring_common.ownership import Claim, ClaimTable, OwnershipConfig

CONFIG = OwnershipConfig.from_params(
    {"parts": {"head": ["gesture", "look_at", "gaze_manager"], "arm_left": ["gesture"]},
     "claim_expiry_s": 3.0})


def table_with(*claims: Claim, now: float = 0.0) -> ClaimTable:
    table = ClaimTable(CONFIG)
    for claim in claims:
        table.update(claim, now)
    return table


def test_the_highest_role_claiming_a_part_owns_it():
    table = table_with(Claim("gaze_manager", "/gm", ("head",)),
                       Claim("look_at", "/la", ("head",), activity="LookAt person 'p1'"))
    assert table.owner("head").role == "look_at"
    assert not table.may_command("gaze_manager", "head")
    assert table.may_command("look_at", "head")
    assert table.held_by("gaze_manager", "head") == "head held by look_at (/la: LookAt person 'p1')"


def test_a_gesture_waits_for_the_roles_below_to_yield_then_they_wait_for_it():
    table = table_with(Claim("gaze_manager", "/gm", ("head",)),
                       Claim("gesture", "/gs", ("head", "arm_left"), activity="gesture 'nod'"))
    assert table.unyielded_below("gesture", ["head"]) == ["gaze_manager"]
    table.update(Claim("gaze_manager", "/gm", (), ("head",)))
    assert table.unyielded_below("gesture", ["head"]) == []
    assert table.owner("head").waiting == ("gaze_manager",)
    table.update(Claim("gesture", "/gs", ()))  # the gesture ends: the head is free again
    assert table.may_command("gaze_manager", "head")
    assert table.owner("head").role == ""


def test_a_claim_not_renewed_expires_and_frees_the_part():
    table = table_with(Claim("gesture", "/gs", ("head",)), now=10.0)
    assert table.expire(12.0) == []
    assert not table.may_command("look_at", "head")
    assert table.expire(13.5) == ["gesture"]
    assert table.may_command("look_at", "head")


def test_an_unlisted_role_ranks_below_every_listed_one():
    table = table_with(Claim("gaze_manager", "/gm", ("head",)))
    assert not table.may_command("someone_else", "head")
    assert table.owner("arm_left").describe() == "arm_left: free"


@pytest.mark.parametrize("params, match", [
    ({}, "parts is missing"),
    ({"parts": {"tail": ["gesture"]}}, "unknown part 'tail'"),
    ({"parts": {"head": []}}, "at least one role"),
    ({"parts": {"head": ["gesture"]}, "handover_timeout_s": -1}, "handover_timeout_s"),
])
def test_bad_configuration_is_refused_with_its_name(params, match):
    with pytest.raises(ValueError, match=match):
        OwnershipConfig.from_params(params)
