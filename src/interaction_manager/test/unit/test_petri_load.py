"""Plan loading: the shipped plans load; every kind of malformed net is rejected precisely."""

from __future__ import annotations

import copy

import pytest
import yaml
from interaction_manager.petri import (
    MAX_ARC_WEIGHT,
    PlanError,
    load_library,
    load_net,
    net_from_dict,
)
from interaction_manager.testing import PLANS_DIR as PLANS

GOOD = {
    "name": "demo",
    "arguments": {"target": None},
    "knowledge": {"count": 0},
    "places": ["a", "b", "done", "failed"],
    "initial_marking": {"a": 1},
    "terminal": {"done": "succeeded", "failed": "failed"},
    "transitions": [
        {
            "name": "go",
            "inputs": ["a"],
            "outputs": ["b"],
            "guard": "present(target) and count < 3",
            "action": {"kind": "navigate", "target_type": "person", "target_id": "${target}"},
            "outcomes": {"succeeded": "done", "failed": "failed"},
            "explain": "going to ${target}",
        }
    ],
}


def variant(**changes):
    data = copy.deepcopy(GOOD)
    t = data["transitions"][0]
    for key, value in changes.items():
        if key.startswith("t_"):
            if value is None:
                t.pop(key[2:], None)
            else:
                t[key[2:]] = value
        elif value is None:
            data.pop(key, None)
        else:
            data[key] = value
    return data


def test_good_plan_loads():
    net = net_from_dict(GOOD, "good.yaml")
    assert net.places == ("a", "b", "done", "failed")
    assert net.transitions[0].inputs == {"a": 1}
    assert net.capabilities == {"/behaviour/navigate"}
    # every outcome has a route; those not given fall back to the failed route
    assert net.transitions[0].action.outcomes["timed_out"] == ("failed",)
    assert net.transitions[0].action.outcomes["succeeded"] == ("done",)


def test_shipped_plans_load():
    lib = load_library(PLANS)
    assert set(lib) == {"warmup", "approach_and_greet", "join_group", "guide", "idle"}
    assert lib["guide"].capabilities == {"/behaviour/navigate", "/behaviour/look_at", "say"}


@pytest.mark.parametrize(
    "changes, message",
    [
        (
            {"t_inputs": ["nowhere"]},
            r"transition 'go'\.inputs: unknown place 'nowhere'; places: a, b",
        ),
        ({"t_outputs": {"b": float("inf")}}, r"outputs\[b\]: weight inf is not an integer"),
        ({"t_inputs": {"a": MAX_ARC_WEIGHT + 1}}, r"inputs\[a\]: weight 11 is outside 1\.\.10"),
        ({"t_inputs": {"a": 0}}, r"weight 0 is outside"),
        ({"t_inputs": {"a": 1.5}}, r"weight 1\.5 is not an integer"),
        ({"t_inputs": {"a": True}}, r"weight True is not an integer"),
        ({"initial_marking": None}, r"initial_marking: missing or empty"),
        ({"initial_marking": {}}, r"initial_marking: missing or empty"),
        ({"initial_marking": {"zz": 1}}, r"initial_marking: unknown place 'zz'"),
        ({"t_action": {"kind": "dance"}}, r"unknown action 'dance'; known: navigate, look_at"),
        ({"t_action": {"kind": "say"}}, r"say needs parameter\(s\) \['text'\]"),
        (
            {"t_action": {"kind": "say", "text": "hi", "volume": 3}},
            r"unknown parameter\(s\) \['volume'\]",
        ),
        ({"t_outcomes": {"succeeded": "done"}}, r"missing route for 'failed'"),
        (
            {"t_outcomes": {"succeeded": "done", "failed": "x"}},
            r"outcomes\.failed: unknown place 'x'",
        ),
        ({"t_outcomes": {"succeeded": "done", "failed": [], "meh": []}}, r"unknown outcome 'meh'"),
        ({"t_outcomes": None}, r"an action needs outcomes"),
        ({"t_guard": "distance(targte) < 2"}, r"guard: unknown name 'targte'"),
        ({"t_guard": "teleport(target)"}, r"unknown function 'teleport'"),
        ({"t_guard": "__import__('os')"}, r"unknown function '__import__'"),
        ({"t_guard": "target.upper()"}, r"unknown function 'target.upper'"),
        ({"t_guard": "(lambda: 1)"}, r"Lambda is not allowed"),
        ({"t_guard": "[x for x in places]"}, r"ListComp is not allowed"),
        ({"t_guard": "count <"}, r"syntax error"),
        ({"t_explain": "to ${nobody}"}, r"explain: unknown name 'nobody'"),
        ({"t_set": {"undeclared": 1}}, r"set\.undeclared: unknown knowledge 'undeclared'"),
        ({"t_cancel": ["ghost"]}, r"cancel: 'ghost' is not a transition with an action"),
        ({"t_typo": 1}, r"unknown field\(s\) \['typo'\]"),
        ({"t_after_s": -1}, r"after_s: -1 is not a finite number"),
        ({"t_inputs": [], "t_event": None}, r"needs at least one input place"),
        (
            {"terminal": {"done": "great"}},
            r"terminal\[done\]: 'great' is not one of succeeded, failed",
        ),
        ({"terminal": None}, r"terminal: expected a mapping"),
        ({"places": ["a", "a"]}, r"duplicate place"),
        ({"name": "bad name"}, r"name: 'bad name' is not an identifier"),
        ({"knowledge": {"people": 1}}, r"reserved"),
        ({"transitions": []}, r"transitions: expected a non-empty list"),
    ],
)
def test_malformed_nets_are_rejected(changes, message):
    with pytest.raises(PlanError, match=r"^bad\.yaml: .*" + message):
        net_from_dict(variant(**changes), "bad.yaml")


def test_duplicate_transition_is_rejected():
    data = copy.deepcopy(GOOD)
    data["transitions"].append(copy.deepcopy(data["transitions"][0]))
    with pytest.raises(PlanError, match="transition 'go': duplicate transition name"):
        net_from_dict(data, "bad.yaml")


def test_load_net_names_the_file(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text(yaml.safe_dump(variant(t_inputs=["nowhere"])))
    with pytest.raises(PlanError, match=r"^broken\.yaml: transition 'go'\.inputs: unknown place"):
        load_net(path)
    path.write_text("name: [unclosed")
    with pytest.raises(PlanError, match=r"^broken\.yaml: cannot read the plan"):
        load_net(path)


def test_library_rejects_two_plans_with_one_name(tmp_path):
    for f in ("one.yaml", "two.yaml"):
        (tmp_path / f).write_text(yaml.safe_dump(GOOD))
    with pytest.raises(PlanError, match=r"two\.yaml: plan name 'demo' already used by one\.yaml"):
        load_library(tmp_path)
