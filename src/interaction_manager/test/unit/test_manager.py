"""The manager: start/stop by name, built-in actions, behaviour routing, missing capabilities."""

from __future__ import annotations

import threading

import pytest
from interaction_manager.actions import ActionOutcome
from interaction_manager.executor import Event
from interaction_manager.manager import FINISHED_KEPT, PlanManager
from interaction_manager.petri import PlanError, net_from_dict
from interaction_manager.testing import StubBehaviours


def plan(name, transitions, places=("a", "b", "done", "failed"), **extra):
    return net_from_dict(
        {
            "name": name,
            "places": list(places),
            "initial_marking": {"a": 1},
            "terminal": {"done": "succeeded", "failed": "failed"},
            "transitions": transitions,
            **extra,
        },
        f"{name}.yaml",
    )


SAY = {
    "name": "talk",
    "inputs": ["a"],
    "action": {"kind": "say", "text": "hi"},
    "outcomes": {"succeeded": "done", "failed": "failed"},
}
PARENT = [
    {
        "name": "child",
        "inputs": ["a"],
        "action": {"kind": "start_plan", "plan": "talker", "wait": True},
        "outcomes": {"succeeded": "done", "failed": "failed", "preempted": "b"},
    }
]


def test_start_stop_and_errors():
    stub = StubBehaviours()
    m = PlanManager({"talker": plan("talker", [SAY])}, stub)
    with pytest.raises(PlanError, match=r"unknown plan 'nope'; plans: talker"):
        m.start("nope")
    m.start("talker", now=0.0)
    with pytest.raises(PlanError, match="already running"):
        m.start("talker")
    m.step(0.0)
    assert stub.running_kinds() == ["say"]
    assert [t.kind for t in m.tasks()] == ["say"]
    assert m.stop("talker", now=1.0)
    assert stub.cancelled == [stub.started[0].request_id]
    assert m.view("talker").state == "stopped"
    assert not m.stop("talker")  # not running any more
    m.start("talker", now=2.0)  # a finished plan can be started again
    assert m.view("talker").state == "running"


def test_behaviour_outcome_delivered_from_another_thread():
    stub = StubBehaviours()
    m = PlanManager({"talker": plan("talker", [SAY])}, stub)
    m.start("talker", now=0.0)
    m.step(0.0)
    worker = threading.Thread(target=stub.finish, args=("say",))
    worker.start()
    worker.join(timeout=5.0)
    assert m.view("talker").state == "running"  # applied at the next step only
    m.step(0.1)
    assert m.view("talker").state == "succeeded"
    assert m.finished[-1].name == "talker"


def test_only_the_latest_finished_runs_are_kept():
    """A robot running for days ends thousands of runs: the summaries' list stays bounded."""
    stub = StubBehaviours()
    m = PlanManager({"talker": plan("talker", [SAY])}, stub)
    for i in range(FINISHED_KEPT + 5):
        m.start("talker", now=float(i))
        m.step(float(i))
        stub.finish("say", message=f"run {i}")
        m.step(i + 0.5)
    assert len(m.finished) == FINISHED_KEPT
    assert m.finished[-1].state == "succeeded" and m.view("talker").state == "succeeded"
    assert m.finished[0].started_at == 5.0  # the oldest five were dropped


def test_missing_capability_fails_the_plan_with_a_clear_message():
    stub = StubBehaviours(absent={"say"})
    m = PlanManager({"talker": plan("talker", [SAY])}, stub)
    assert m.missing_capabilities("talker") == ["capability say is not running"]
    m.start("talker", now=0.0)
    m.step(0.0)
    view = m.view("talker")
    assert view.state == "failed"
    assert view.message == "say of transition 'talk' unavailable: capability say is not running"
    assert stub.started == []  # nothing was sent to a server that is not there


def test_start_plan_waits_for_the_child_and_routes_its_outcome():
    stub = StubBehaviours()
    m = PlanManager({"talker": plan("talker", [SAY]), "parent": plan("parent", PARENT)}, stub)
    m.start("parent", now=0.0)
    m.step(0.0)
    assert m.view("talker").state == "running" and m.view("parent").state == "running"
    stub.finish("say", "failed", "mute")
    m.step(1.0)
    assert m.view("talker").state == "failed"
    parent = m.view("parent")
    assert parent.state == "failed"
    assert (
        parent.message
        == "start_plan of transition 'child' failed: talker: say of transition 'talk' failed: mute"
    )


def test_stopping_the_parent_stops_the_child_and_its_actions():
    stub = StubBehaviours()
    m = PlanManager({"talker": plan("talker", [SAY]), "parent": plan("parent", PARENT)}, stub)
    m.start("parent", now=0.0)
    m.step(0.0)
    m.stop("parent", now=1.0)
    assert m.view("talker").state == "stopped"
    assert stub.cancelled == [stub.started[0].request_id]


def test_start_plan_with_bad_arguments_is_an_invalid_outcome():
    bad = [
        {
            "name": "child",
            "inputs": ["a"],
            "action": {"kind": "start_plan", "plan": "talker", "args": {"x": 1}},
            "outcomes": {"succeeded": "done", "failed": "failed"},
        }
    ]
    m = PlanManager(
        {"talker": plan("talker", [SAY]), "parent": plan("parent", bad)}, StubBehaviours()
    )
    m.start("parent", now=0.0)
    m.step(0.0)
    assert m.view("parent").message.startswith(
        "start_plan of transition 'child' invalid: plan talker: unknown argument"
    )


def test_wait_action_and_stop_plan():
    waiting = [
        {
            "name": "pause",
            "inputs": ["a"],
            "action": {"kind": "wait", "duration_s": 2.0},
            "outcomes": {"succeeded": "b", "failed": "failed"},
        },
        {
            "name": "halt",
            "inputs": ["b"],
            "action": {"kind": "stop_plan", "plan": "talker"},
            "outcomes": {"succeeded": "done", "failed": "failed"},
        },
    ]
    stub = StubBehaviours()
    m = PlanManager({"talker": plan("talker", [SAY]), "waiter": plan("waiter", waiting)}, stub)
    m.start("talker", now=0.0)
    m.start("waiter", now=0.0)
    m.step(0.0)
    m.step(1.9)
    assert m.view("waiter").state == "running" and m.view("talker").state == "running"
    m.step(2.0)
    assert m.view("waiter").state == "succeeded"
    assert m.view("talker").state == "stopped" and m.view("talker").message == "stopped by waiter"


def test_send_events_facts_and_outputs():
    waits = [
        {
            "name": "on_go",
            "event": "go",
            "inputs": ["a"],
            "outputs": ["b"],
            "guard": "event.n == n",
            "emit": {"got": "${event.n}"},
        },
        {"name": "end", "inputs": ["b"], "outputs": ["done"]},
    ]
    m = PlanManager({"w": plan("w", waits, knowledge={"n": 0})}, StubBehaviours())
    with pytest.raises(PlanError, match="not running"):
        m.send("w", {"n": 1})
    m.start("w", now=0.0)
    m.send("w", {"n": 3})
    m.post_event(Event("go", {"n": 2}))
    m.step(0.0)
    assert m.view("w").state == "running"
    m.send("w", event=Event("go", {"n": 3}))
    m.step(1.0)
    assert m.view("w").state == "succeeded"
    assert m.drain_outputs() == [("w", "got", 3)]


def test_shared_facts_reach_every_plan():
    guarded = [
        {
            "name": "go",
            "inputs": ["a"],
            "outputs": ["done"],
            "guard": "present('p1') and plan_running('other')",
        }
    ]
    other = [{"name": "stay", "event": "never", "inputs": ["a"], "outputs": ["done"]}]
    m = PlanManager({"g": plan("g", guarded), "other": plan("other", other)}, StubBehaviours())
    m.start("g", now=0.0)
    m.start("other", now=0.0)
    m.step(0.0)
    assert m.view("g").state == "running"
    m.update_facts({"people": {"p1": {"present": True}}})
    m.step(1.0)
    assert m.view("g").state == "succeeded"


def test_views_list_every_plan():
    m = PlanManager({"talker": plan("talker", [SAY])}, StubBehaviours(absent={"say"}))
    (view,) = m.views()
    assert (view.name, view.state, view.missing_capabilities) == (
        "talker",
        "idle",
        ["capability say is not running"],
    )
    assert ActionOutcome("succeeded").outcome == "succeeded"
    with pytest.raises(ValueError, match="outcome 'great' is not one of"):
        ActionOutcome("great")


GAZE = {
    "name": "look_around",
    "inputs": ["a"],
    "action": {"kind": "gaze", "mode": "conversation"},
    "outcomes": {"succeeded": "done", "failed": "failed", "unavailable": "b"},
}


def test_gaze_action_routes_to_the_behaviours_and_needs_the_planner():
    net = plan("gazer", [GAZE])
    assert net.capabilities == {"/conversation_gaze/enable"}
    stub = StubBehaviours(auto={"gaze": "succeeded"})
    m = PlanManager({"gazer": net}, stub)
    m.start("gazer", now=0.0)
    m.step(0.0)
    assert [(r.kind, r.params) for r in stub.started] == [("gaze", {"mode": "conversation"})]
    m.step(0.1)
    assert m.view("gazer").state == "succeeded"
    absent = StubBehaviours(absent={"/conversation_gaze/enable"})
    m = PlanManager({"gazer": plan("gazer", [GAZE])}, absent)
    assert m.missing_capabilities("gazer") == [
        "capability /conversation_gaze/enable is not running"
    ]
    m.start("gazer", now=0.0)
    m.step(0.0)
    assert absent.started == [] and m.view("gazer").marking.get("b") == 1
