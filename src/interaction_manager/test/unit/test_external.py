"""Goals of other clients hold the autonomous planner (interaction_manager.external)."""

import math

import pytest
from interaction_manager.external import ExternalGoals

ACTIVE, PENDING, SUCCEEDED, PREEMPTED = 1, 0, 3, 2
NAV = "/behaviour/navigate"


def test_own_goals_do_not_hold_and_others_do_while_they_run_and_hold_s_after():
    hold = ExternalGoals("/interaction_manager", hold_s=30.0)
    assert hold.update(NAV, [("/interaction_manager-3-10.0", ACTIVE)], 10.0) == []
    assert not hold.held(10.0)
    assert hold.update(NAV, [("/interaction_manager-3-10.0", PREEMPTED),
                             ("/navigate_42_17-1-11.0", PENDING)], 11.0) == [
        "/navigate_42_17-1-11.0"]
    assert hold.held(11.0) and math.isinf(hold.remaining_s(11.0))
    assert hold.running(NAV) == [f"{NAV}: /navigate_42_17-1-11.0"]
    assert "goals of other clients are running" in hold.reason(12.0)
    hold.update(NAV, [("/navigate_42_17-1-11.0", SUCCEEDED)], 40.0)
    assert hold.running() == []
    assert hold.remaining_s(55.0) == pytest.approx(15.0)
    assert "15 s more" in hold.reason(55.0)
    assert not hold.held(70.0) and hold.reason(70.0) == ""


def test_a_name_that_only_starts_like_the_managers_is_another_client():
    hold = ExternalGoals("/interaction_manager")
    hold.update(NAV, [("/interaction_manager_test-1-1.0", ACTIVE)], 1.0)
    assert hold.held(1.0)


def test_a_delegates_goals_are_the_managers_own():
    """The co-speech server's Gesture goals play the manager's say: no hold."""
    hold = ExternalGoals("/interaction_manager", delegates=("/co_speech_server",))
    hold.update("/behaviour/gesture", [("/co_speech_server-1-1.0", ACTIVE)], 1.0)
    hold.update("/behaviour/gesture", [], 2.0)
    assert not hold.held(1.0) and not hold.held(2.0)
    hold.update("/behaviour/gesture", [("/co_speech_server_x-1-3.0", ACTIVE)], 3.0)
    assert hold.held(3.0)


def test_the_end_of_a_hold_is_reported_once():
    hold = ExternalGoals("/im", hold_s=5.0)
    assert not hold.hold_ended(0.0)
    hold.update(NAV, [("/cli-1-1.0", ACTIVE)], 1.0)
    assert not hold.hold_ended(1.0)
    hold.update(NAV, [], 2.0)
    assert not hold.hold_ended(6.0)
    assert hold.hold_ended(7.5)
    assert not hold.hold_ended(8.0)


def test_facts_for_the_plans():
    hold = ExternalGoals("/im", hold_s=5.0)
    hold.update(NAV, [("/cli-1-1.0", ACTIVE)], 1.0)
    facts = hold.facts(2.0, autonomous=True)
    assert facts["held"] and facts["remaining_s"] == -1.0
    assert facts["external_goals"] == [f"{NAV}: /cli-1-1.0"]


def test_a_negative_hold_is_refused():
    with pytest.raises(ValueError, match="external_hold_s"):
        ExternalGoals("/im", hold_s=-1.0)
