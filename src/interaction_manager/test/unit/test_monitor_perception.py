"""The monitor's view of social_perception's learned networks (monitor/perception.py), no ROS."""

from __future__ import annotations

import json
import math
import threading
from pathlib import Path

import pytest
import yaml
from interaction_manager.monitor.config import MonitorConfig
from interaction_manager.monitor.perception import (
    NOT_RUNNING,
    LearnedPerception,
    unavailable_view,
)
from interaction_manager.monitor.state import MonitorState

CONFIG = Path(__file__).resolve().parents[2] / "config" / "monitor.yaml"


def strict_json(view: dict) -> dict:
    """The view as the page gets it: JSON.parse refuses NaN and Infinity, so must this."""
    return json.loads(json.dumps(view, allow_nan=False))


def person(view: dict, pid: str) -> dict:
    found = [p for p in view["people"] if p["id"] == pid]
    assert len(found) == 1, view["people"]
    return found[0]


@pytest.fixture
def lp() -> LearnedPerception:
    lp = LearnedPerception(stale_after_s=2.0, source="/humans/persons/<id>/{willingness, ...}")
    lp.track(["p1", "p2"])
    return lp


def test_nothing_published_says_no_learned_perception_running(lp: LearnedPerception) -> None:
    view = strict_json(lp.view(100.0, speaking=["p1"]))
    assert view["running"] is False
    assert view["message"].startswith(NOT_RUNNING)
    assert "/humans/persons/<id>/{willingness" in view["message"]  # the topics it reads
    assert view["people"] == [], "no empty table of tracked people without any output"


def test_fresh_outputs_of_the_three_networks(lp: LearnedPerception) -> None:
    assert lp.put_willingness("p1", 10.0, "greet", [0.1, 0.2, 0.7], person_id="p1")
    assert lp.put_engagement_value("p1", 10.1, 0.634)
    assert lp.put_engagement_level("p1", 10.1, 3)
    assert lp.put_addressee("p2", 10.2, "left", [0.2, 0.5, 0.3], person_id="p2")
    view = strict_json(lp.view(10.5, speaking=["p2"]))
    assert view["running"] is True and view["message"] == ""
    p1, p2 = person(view, "p1"), person(view, "p2")
    assert p1["willingness"] == {
        "action": "greet",
        "probabilities": [["wait", 0.1], ["look", 0.2], ["greet", 0.7]],
        "age_s": 0.5, "stale": False, "valid": True, "error": "",
    }  # fmt: skip
    assert p1["engagement"]["value"] == 0.63 and p1["engagement"]["level"] == "engaged"
    assert p1["engagement"]["age_s"] == 0.4 and not p1["engagement"]["stale"]
    assert p1["addressee"] is None and p1["speaking"] is False
    assert p2["speaking"] is True and p2["willingness"] is None
    assert p2["addressee"]["addressee"] == "left"
    assert p2["addressee"]["probabilities"][1] == ["left", 0.5]


def test_outputs_go_stale_and_the_view_says_the_networks_went_quiet(
    lp: LearnedPerception,
) -> None:
    lp.put_willingness("p1", 10.0, "look", [0.2, 0.6, 0.2])
    lp.put_engagement_value("p2", 11.5, 0.2)
    view = lp.view(12.4)
    assert person(view, "p1")["willingness"]["stale"] is True  # 2.4 s > 2 s
    assert person(view, "p1")["willingness"]["age_s"] == 2.0  # whole seconds once stale
    assert person(view, "p2")["engagement"]["stale"] is False
    assert view["running"] is True  # p2's engagement is 0.9 s old
    view = lp.view(15.0)
    assert not view["running"] and view["message"] == f"{NOT_RUNNING}: no output for 3 s"
    # the last outputs are still shown, greyed (stale), not dropped
    assert person(view, "p1")["willingness"]["action"] == "look"
    # a stale age moves in whole seconds: the section does not change every tick
    assert lp.view(15.55) == lp.view(15.95)


def test_engagement_is_stale_when_one_of_its_parts_is(lp: LearnedPerception) -> None:
    lp.put_engagement_value("p1", 10.0, 0.5)
    lp.put_engagement_level("p1", 13.0, 2)
    e = person(lp.view(13.1), "p1")["engagement"]
    assert (e["value"], e["level"], e["stale"], e["age_s"]) == (0.5, "engaging", True, 3.0)


@pytest.mark.parametrize(
    ("probabilities", "why"),
    [
        ([math.nan, 0.5, 0.5], "not finite"),
        ([0.2, math.inf, 0.1], "not finite"),
        ([0.5, 0.5], "2 probabilities, expected 3"),
        ([0.5, 1.5, -1.0], "not in [0, 1]"),
        (["a", 0.1, 0.2], "not numbers"),
    ],
)
def test_bad_probabilities_mark_the_entry_invalid(
    lp: LearnedPerception, probabilities: list, why: str
) -> None:
    lp.put_willingness("p1", 10.0, "greet", [0.1, 0.2, 0.7])
    lp.put_willingness("p1", 10.2, "greet", probabilities)
    lp.put_addressee("p2", 10.2, "robot", probabilities)
    view = strict_json(lp.view(10.3))  # no NaN reaches the JSON
    for pid, kind in (("p1", "willingness"), ("p2", "addressee")):
        e = person(view, pid)[kind]
        assert e["valid"] is False and why in e["error"], e
        assert e["probabilities"] == [] and e["age_s"] == 0.1
    assert any(why in err for err in view["errors"])
    # a good message afterwards makes it valid again
    lp.put_willingness("p1", 10.4, "wait", [0.8, 0.1, 0.1])
    assert person(lp.view(10.5), "p1")["willingness"]["valid"] is True


def test_other_bad_values_are_named(lp: LearnedPerception) -> None:
    lp.put_willingness("p1", 10.0, "dance", [0.1, 0.2, 0.7])
    lp.put_engagement_value("p1", 10.0, math.nan)
    lp.put_engagement_level("p1", 10.0, 9)
    lp.put_addressee("p2", 10.0, "robot", [0.8, 0.1, 0.1], person_id="p7")
    view = strict_json(lp.view(10.0))
    p1, p2 = person(view, "p1"), person(view, "p2")
    assert "unknown action 'dance'" in p1["willingness"]["error"]
    assert "engagement value nan" in p1["engagement"]["error"]
    assert "level 9 is not a REP-155 code" in p1["engagement"]["error"]
    assert p1["engagement"]["value"] is None and not p1["engagement"]["valid"]
    assert "addressee on p2's topic names 'p7'" in p2["addressee"]["error"]


def test_untracked_person_is_dropped_and_noted(lp: LearnedPerception) -> None:
    assert not lp.put_willingness("p9", 10.0, "greet", [0.1, 0.2, 0.7])
    view = lp.view(10.1)
    assert [p["id"] for p in view["people"]] == ["p1", "p2"]  # tracked ones, no p9
    assert view["errors"] == ["ignored willingness of 'p9': not tracked"]
    assert lp.view(50.0)["errors"] == [], "a problem is listed for 30 s"


def test_a_person_gone_is_forgotten(lp: LearnedPerception) -> None:
    lp.put_willingness("p1", 10.0, "greet", [0.1, 0.2, 0.7])
    lp.put_willingness("p2", 10.0, "wait", [0.7, 0.2, 0.1])
    lp.track(["p2"])
    view = lp.view(10.1)
    assert [p["id"] for p in view["people"]] == ["p2"]
    lp.track(["p1", "p2"])  # back again: nothing of before is shown as theirs
    assert person(lp.view(10.2), "p1")["willingness"] is None
    assert not lp.put_engagement_value("p3", 10.3, 0.5)  # never tracked


def test_threads_putting_while_the_view_is_read(lp: LearnedPerception) -> None:
    stop = threading.Event()

    def writer() -> None:
        t = 0.0
        while not stop.is_set():
            t += 0.01
            lp.put_willingness("p1", t, "look", [0.2, 0.6, 0.2])
            lp.track(["p1", "p2"] if int(t * 10) % 2 else ["p2"])

    th = threading.Thread(target=writer)
    th.start()
    try:
        for _ in range(300):
            strict_json(lp.view(1.0))
    finally:
        stop.set()
        th.join()


def test_unavailable_view_and_the_default_section() -> None:
    v = unavailable_view("social_perception is not installed", 2.0)
    assert v["message"] == f"{NOT_RUNNING}: social_perception is not installed"
    section = MonitorState().get("perception")
    assert section["known"] is False and section["people"] == []
    assert section["message"].startswith(NOT_RUNNING)
    with pytest.raises(ValueError, match="stale_after_s"):
        LearnedPerception(stale_after_s=math.nan)


def test_config_tunable_default_and_yaml() -> None:
    assert MonitorConfig().perception_stale_after_s == 2.0
    shipped = MonitorConfig.from_params(yaml.safe_load(CONFIG.read_text()))
    assert shipped.perception_stale_after_s == 2.0
    for bad in (0, -1.0, math.nan, "2"):
        with pytest.raises(ValueError, match="perception_stale_after_s"):
            MonitorConfig(perception_stale_after_s=bad)
