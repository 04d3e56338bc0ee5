"""Firing semantics of one plan run: enabling, concurrency, conflicts, guards, events, outcomes."""

from __future__ import annotations

import pytest
from interaction_manager.actions import ActionOutcome
from interaction_manager.executor import FAILED, RUNNING, STOPPED, SUCCEEDED, Event, PlanRun
from interaction_manager.petri import PlanError, net_from_dict


def net(transitions, places=("a", "b", "c", "d", "done", "failed"), marking=None, **extra):
    return net_from_dict(
        {
            "name": "t",
            "places": list(places),
            "initial_marking": marking or {"a": 1},
            "terminal": {"done": "succeeded", "failed": "failed"},
            "transitions": transitions,
            **extra,
        },
        "t.yaml",
    )


def say(text="hi"):
    return {"kind": "say", "text": text}


def test_chain_fires_to_quiescence_and_succeeds(port):
    run = PlanRun(
        net(
            [
                {"name": "ab", "inputs": ["a"], "outputs": ["b"]},
                {"name": "bdone", "inputs": ["b"], "outputs": ["done"]},
            ]
        ),
        {},
        0.0,
        port,
    )
    run.step(0.0)
    assert run.state == SUCCEEDED
    assert [f.transition for f in run.history][:2] == ["ab", "bdone"]
    assert run.message == "reached done"


def test_arc_weights_need_enough_tokens(port):
    n = net([{"name": "two", "inputs": {"a": 2}, "outputs": ["done"]}], marking={"a": 1})
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)  # one token is not enough, nothing else can fire: deadlock
    assert run.state == FAILED
    assert run.message == "deadlock: no transition can fire from marking a=1"
    run2 = PlanRun(n.__class__(**{**n.__dict__, "initial_marking": {"a": 2}}), {}, 0.0, port)
    run2.step(0.0)
    assert run2.state == SUCCEEDED


def test_concurrent_branches_run_actions_at_once_and_join(port):
    n = net(
        [
            {"name": "fork", "inputs": ["a"], "outputs": ["b", "c"]},
            {
                "name": "left",
                "inputs": ["b"],
                "action": say("l"),
                "outcomes": {"succeeded": "d", "failed": "failed"},
            },
            {
                "name": "right",
                "inputs": ["c"],
                "action": say("r"),
                "outcomes": {"succeeded": "d", "failed": "failed"},
            },
            {"name": "join", "inputs": {"d": 2}, "outputs": ["done"]},
        ]
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    assert [r.params["text"] for r in port.started] == ["l", "r"]  # both running together
    assert run.state == RUNNING and len(run.running) == 2
    run.deliver(port.started[1].request_id, ActionOutcome("succeeded"))
    run.step(1.0)
    assert run.state == RUNNING and run.marking["d"] == 1
    run.deliver(port.started[0].request_id, ActionOutcome("succeeded"))
    run.step(2.0)
    assert run.state == SUCCEEDED


@pytest.mark.parametrize(
    "priorities, winner", [((0, 0), "first"), ((0, 5), "second"), ((3, 1), "first")]
)
def test_conflict_is_resolved_by_priority_then_order(port, priorities, winner):
    n = net(
        [
            {"name": "first", "inputs": ["a"], "outputs": ["b"], "priority": priorities[0]},
            {"name": "second", "inputs": ["a"], "outputs": ["c"], "priority": priorities[1]},
            {"name": "end_b", "inputs": ["b"], "outputs": ["done"]},
            {"name": "end_c", "inputs": ["c"], "outputs": ["done"]},
        ]
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    assert run.history[0].transition == winner
    assert {f.transition for f in run.history} & {"first", "second"} == {winner}


def test_guard_waits_for_knowledge(port):
    n = net(
        [{"name": "go", "inputs": ["a"], "outputs": ["done"], "guard": "ready and count >= 2"}],
        knowledge={"ready": False, "count": 0},
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    assert run.state == RUNNING and run.marking["a"] == 1  # waiting on a guard is not a deadlock
    run.update_knowledge({"ready": True, "count": 1})
    run.step(1.0)
    assert run.state == RUNNING
    run.update_knowledge({"count": 2})
    run.step(2.0)
    assert run.state == SUCCEEDED
    with pytest.raises(PlanError, match=r"unknown knowledge \['nope'\]"):
        run.update_knowledge({"nope": 1})


def test_guards_read_the_social_state_through_functions(port):
    n = net(
        [
            {
                "name": "go",
                "inputs": ["a"],
                "outputs": ["done"],
                "guard": "present(target) and distance(target) < 2.5",
            }
        ],
        arguments={"target": None},
    )
    run = PlanRun(n, {"target": "p1"}, 0.0, port)
    run.step(0.0)
    assert run.state == RUNNING
    run.kb.update({"people": {"p1": {"present": True, "distance": 3.0}}})
    run.step(1.0)
    assert run.state == RUNNING
    run.kb.update({"people": {"p1": {"present": True, "distance": 2.0}}})
    run.step(2.0)
    assert run.state == SUCCEEDED


def test_set_writes_knowledge_and_emit_sends_outputs(port):
    n = net(
        [
            {
                "name": "count",
                "inputs": ["a"],
                "outputs": ["done"],
                "set": {"count": "${count + 1}", "who": "person ${target}"},
                "emit": {"greeted": "${target}"},
            }
        ],
        knowledge={"count": 1, "who": ""},
        arguments={"target": None},
    )
    run = PlanRun(n, {"target": "p7"}, 0.0, port)
    run.step(0.0)
    assert run.kb["count"] == 2 and run.kb["who"] == "person p7"
    assert run.drain_outputs() == [("greeted", "p7")]
    assert run.drain_outputs() == []


def test_after_s_delays_enabling(port):
    n = net([{"name": "later", "inputs": ["a"], "outputs": ["done"], "after_s": 2.0}])
    run = PlanRun(n, {}, 10.0, port)
    run.step(11.9)
    assert run.state == RUNNING
    run.step(12.0)
    assert run.state == SUCCEEDED


def test_after_s_as_expression(port):
    n = net(
        [{"name": "later", "inputs": ["a"], "outputs": ["done"], "after_s": "${wait * 2}"}],
        knowledge={"wait": 1.5},
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(2.9)
    assert run.state == RUNNING
    run.step(3.0)
    assert run.state == SUCCEEDED


def test_events_fire_waiting_transitions_and_unused_events_are_dropped(port):
    n = net(
        [
            {
                "name": "on_hello",
                "event": "hello",
                "inputs": ["a"],
                "outputs": ["done"],
                "guard": "event.person == 'p2'",
                "explain": "hello from ${event.person}",
            }
        ]
    )
    run = PlanRun(n, {}, 0.0, port)
    run.post_event(Event("bye", {"person": "p2"}))
    run.post_event(Event("hello", {"person": "p1"}))
    run.step(0.0)
    assert run.state == RUNNING
    assert [f.explanation for f in run.history] == ["event bye dropped", "event hello dropped"]
    assert run.kb["event"] == {}  # the event is only visible while it is handled
    run.post_event(Event("hello", {"person": "p2"}))
    run.step(1.0)
    assert run.state == SUCCEEDED
    assert run.history[-2].explanation == "hello from p2"


def test_one_event_fires_every_enabled_transition_once(port):
    n = net(
        [
            {"name": "fork", "inputs": ["a"], "outputs": {"b": 1, "c": 1}},
            {"name": "on_b", "event": "go", "inputs": ["b"], "outputs": ["d"]},
            {"name": "on_c", "event": "go", "inputs": ["c"], "outputs": ["d"]},
            {"name": "again", "event": "go", "inputs": ["d"], "outputs": ["failed"]},
            {"name": "join", "inputs": {"d": 2}, "outputs": ["done"]},
        ]
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    run.post_event(Event("go"))
    run.step(1.0)
    fired = [f.transition for f in run.history]
    assert fired[:3] == ["fork", "on_b", "on_c"]
    assert "again" in fired  # d was marked during the same event, checked after on_b / on_c
    assert run.state == FAILED


@pytest.mark.parametrize(
    "outcome, place",
    [
        ("succeeded", "b"),
        ("failed", "c"),
        ("timed_out", "d"),
        ("preempted", "c"),
        ("unavailable", "c"),
    ],
)
def test_action_outcomes_are_routed_to_their_places(port, outcome, place):
    n = net(
        [
            {
                "name": "act",
                "inputs": ["a"],
                "action": say(),
                "outcomes": {"succeeded": "b", "failed": "c", "timed_out": "d"},
            }
        ]
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    (request,) = port.started
    assert request.kind == "say" and request.plan == "t" and request.transition == "act"
    run.deliver(request.request_id, ActionOutcome(outcome, "why"))
    run.step(1.0)
    assert {p: k for p, k in run.marking.items() if k} == {place: 1}
    run.deliver(request.request_id, ActionOutcome("succeeded"))  # a late duplicate is ignored
    run.step(2.0)
    assert {p: k for p, k in run.marking.items() if k} == {place: 1}


def test_failure_message_names_the_action_and_its_reason(port):
    n = net(
        [
            {
                "name": "approach",
                "inputs": ["a"],
                "action": {"kind": "navigate", "target_id": "p1"},
                "outcomes": {"succeeded": "done", "failed": "failed"},
            }
        ]
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    run.deliver(
        port.started[0].request_id, ActionOutcome("unavailable", "no server /behaviour/navigate")
    )
    run.step(1.0)
    assert run.state == FAILED
    assert (
        run.message
        == "navigate of transition 'approach' unavailable: no server /behaviour/navigate"
    )


def test_templates_render_action_parameters_with_types(port):
    n = net(
        [
            {
                "name": "go",
                "inputs": ["a"],
                "outputs": ["b"],
                "action": {
                    "kind": "navigate",
                    "target_id": "${target}",
                    "pose": "${place('desk')}",
                    "timeout": "${t}",
                },
                "outcomes": {"succeeded": "done", "failed": "failed"},
            }
        ],
        arguments={"target": None, "t": 5},
    )
    run = PlanRun(n, {"target": "p3"}, 0.0, port, facts={"places": {"desk": [1.0, 2.0, 0.5]}})
    run.step(0.0)
    assert port.started[0].params == {"target_id": "p3", "pose": [1.0, 2.0, 0.5], "timeout": 5}


def test_cancel_preempts_a_running_action(port):
    n = net(
        [
            {"name": "fork", "inputs": ["a"], "outputs": ["b", "c"]},
            {
                "name": "track",
                "inputs": ["b"],
                "action": {"kind": "look_at", "target_id": "p1"},
                "outcomes": {"succeeded": "failed", "failed": "failed", "preempted": []},
            },
            {
                "name": "talk",
                "inputs": ["c"],
                "action": say(),
                "outcomes": {"succeeded": "d", "failed": "failed"},
            },
            {"name": "stop_tracking", "inputs": ["d"], "outputs": ["done"], "cancel": ["track"]},
        ]
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    track, talk = port.started
    run.deliver(talk.request_id, ActionOutcome("succeeded"))
    run.step(1.0)
    assert port.cancelled[0] == track.request_id
    assert run.state == SUCCEEDED


def test_terminal_place_cancels_the_other_running_actions(port):
    n = net(
        [
            {"name": "fork", "inputs": ["a"], "outputs": ["b", "c"]},
            {
                "name": "slow",
                "inputs": ["b"],
                "action": say("slow"),
                "outcomes": {"succeeded": "d", "failed": "d"},
            },
            {
                "name": "quit",
                "event": "abort",
                "inputs": ["c"],
                "outputs": ["failed"],
                "explain": "aborted",
            },
        ]
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    run.post_event(Event("abort"))
    run.step(1.0)
    assert run.state == FAILED and run.message == "reached failed: aborted"
    assert port.cancelled == [port.started[0].request_id]
    assert run.running == {}


def test_stop_cancels_actions(port):
    n = net(
        [
            {
                "name": "act",
                "inputs": ["a"],
                "action": say(),
                "outcomes": {"succeeded": "done", "failed": "failed"},
            }
        ]
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    run.stop(1.0, "operator")
    assert run.state == STOPPED and run.message == "operator"
    assert port.cancelled == [port.started[0].request_id]
    run.step(2.0)  # nothing happens after the end
    assert run.state == STOPPED


def test_livelock_is_detected(port):
    n = net([{"name": "spin", "inputs": ["a"], "outputs": ["a"]}])
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    assert run.state == FAILED and run.message.startswith("livelock: more than")


def test_guard_that_cannot_be_evaluated_fails_the_plan_with_its_name(port):
    n = net(
        [{"name": "cmp", "inputs": ["a"], "outputs": ["done"], "guard": "count < 'x'"}],
        knowledge={"count": 1},
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    assert run.state == FAILED
    assert run.message.startswith("guard of transition 'cmp': cannot evaluate \"count < 'x'\"")


def test_arguments_are_checked(port):
    n = net(
        [{"name": "go", "inputs": ["a"], "outputs": ["done"]}],
        arguments={"target": None, "speed": 1.0},
    )
    with pytest.raises(PlanError, match=r"missing argument\(s\) \['target'\]"):
        PlanRun(n, {}, 0.0, port)
    with pytest.raises(PlanError, match=r"unknown argument\(s\) \['targte'\]"):
        PlanRun(n, {"target": "p1", "targte": "p1"}, 0.0, port)
    run = PlanRun(n, {"target": "p1"}, 0.0, port)
    assert run.args == {"target": "p1", "speed": 1.0}


def test_runs_of_one_net_are_independent(port):
    n = net(
        [{"name": "go", "inputs": ["a"], "outputs": ["done"], "guard": "ready"}],
        knowledge={"ready": False},
    )
    one, two = PlanRun(n, {}, 0.0, port), PlanRun(n, {}, 0.0, port)
    one.update_knowledge({"ready": True})
    one.step(0.0)
    two.step(0.0)
    assert (one.state, two.state) == (SUCCEEDED, RUNNING)
    assert two.marking == {"a": 1}


def test_a_failure_names_its_own_cause_not_an_earlier_best_effort_one(port):
    """A best-effort action that failed and was routed on is not why a later branch fails."""
    run = PlanRun(
        net(
            [
                {"name": "try", "inputs": ["a"], "action": say("maybe"),
                 "outcomes": {"succeeded": "b", "failed": "b"}},
                {"name": "give_up", "inputs": ["b"], "outputs": ["failed"], "event": "quit",
                 "explain": "gave up on request"},
            ]
        ),
        {},
        0.0,
        port,
    )  # fmt: skip
    run.step(0.0)
    run.deliver(port.started[0].request_id, ActionOutcome("failed", "no voice"))
    run.step(0.1)
    assert run.state == RUNNING and run.marking["b"] == 1
    run.post_event(Event("quit"))
    run.step(0.2)
    assert (run.state, run.message) == (FAILED, "reached failed: gave up on request")


def test_a_cancel_that_ends_the_run_stops_the_firing_there(port):
    """The cancelled action's ``preempted`` route reaches ``failed``: the run ends once, with
    that cause; the cancelling transition produces no tokens and starts no action."""
    n = net(
        [
            {"name": "fork", "inputs": ["a"], "outputs": ["b", "c"]},
            {
                "name": "track",
                "inputs": ["b"],
                "action": {"kind": "look_at", "target_id": "p1"},
                "outcomes": {"succeeded": "d", "failed": "failed", "preempted": "failed"},
            },
            {
                "name": "greet",
                "inputs": ["c"],
                "outputs": ["d"],
                "cancel": ["track"],
                "action": say("hello"),
                "outcomes": {"succeeded": "done", "failed": "failed"},
            },
        ]
    )
    run = PlanRun(n, {}, 0.0, port)
    run.step(0.0)
    assert run.state == FAILED, run.message
    assert run.message == "look_at of transition 'track' preempted: cancelled by greet"
    assert [r.transition for r in port.started] == ["track"], "greet's action was started"
    assert run.marking.get("d", 0) == 0, "greet's output tokens were produced"
    assert run.running == {}
    ends = [f for f in run.history if not f.transition and "failed:" in f.explanation]
    assert len(ends) == 1, [f.explanation for f in run.history]
