"""The social state analyzer: facts relative to the robot, intent, engagement, events."""

from __future__ import annotations

import math
import re

import pytest
from interaction_manager.social import (
    Observation,
    SocialParams,
    SocialStateAnalyzer,
    diff_events,
    load_estimator,
)

ROBOT = (0.0, 0.0, 0.0)


def facing_at(pid, x, y=0.0, speed=0.0, **kw):
    """A person at (x, y) looking at the robot at the origin."""
    return Observation(pid, x, y, math.atan2(-y, -x), vx=speed, **kw)


def run(analyzer, t0, t1, obs_fn, dt=0.1):
    t = t0
    state = None
    while t <= t1 + 1e-9:
        state = analyzer.update(t, ROBOT, obs_fn(t))
        t += dt
    return state


def test_distance_facing_and_bearing():
    a = SocialStateAnalyzer()
    s = a.update(
        0.0, (1.0, 1.0, math.pi / 2), [Observation("p1", 1.0, 3.0, -math.pi / 2, posture=2)]
    )
    f = s.people["p1"]
    assert f.distance == pytest.approx(2.0)
    assert f.gaze_angle == pytest.approx(0.0) and f.facing
    assert f.bearing == pytest.approx(0.0)  # straight ahead of the robot
    assert f.posture == "sitting"
    s = a.update(0.1, (1.0, 1.0, 0.0), [Observation("p1", 1.0, 3.0, math.pi / 2)])
    assert not s.people["p1"].facing and s.people["p1"].bearing == pytest.approx(math.pi / 2)


def test_wants_to_interact_after_standing_and_facing_for_the_hold_time():
    params = SocialParams(interact_hold_s=2.0)
    a = SocialStateAnalyzer(params)
    s = run(a, 0.0, 1.8, lambda t: [facing_at("p7", 1.5)])
    assert not s.people["p7"].wants_to_interact
    assert s.people["p7"].reason == "facing the robot within 2.5 m for 1.8 s"
    s = run(a, 1.9, 2.1, lambda t: [facing_at("p7", 1.5)])
    assert s.people["p7"].wants_to_interact
    assert s.people["p7"].reason == "facing the robot within 2.5 m for 2 s (now 1.5 m away)"


@pytest.mark.parametrize(
    "obs",
    [
        facing_at("p6", 1.5, speed=1.0),  # walking past, towards the robot
        facing_at("p6", 3.5),  # too far
        Observation("p6", 1.5, 0.0, 0.0),  # back turned
    ],
)
def test_no_intent_when_walking_far_or_looking_away(obs):
    s = run(SocialStateAnalyzer(), 0.0, 5.0, lambda t: [obs])
    assert not s.people["p6"].wants_to_interact


def test_intent_is_released_after_looking_away_for_release_s():
    a = SocialStateAnalyzer(SocialParams(interact_hold_s=1.0, release_s=1.0))
    run(a, 0.0, 1.2, lambda t: [facing_at("p7", 1.5)])
    s = run(a, 1.3, 2.0, lambda t: [Observation("p7", 1.5, 0.0, 0.0)])
    assert s.people["p7"].wants_to_interact  # a glance away is not enough
    s = run(a, 2.1, 2.5, lambda t: [Observation("p7", 1.5, 0.0, 0.0)])
    assert not s.people["p7"].wants_to_interact


def test_engagement_rises_and_falls_with_hysteresis():
    a = SocialStateAnalyzer(SocialParams(window_s=1.0))
    levels = []
    for k in range(30):
        s = a.update(0.1 * k, ROBOT, [facing_at("p1", 1.0)])
        levels.append(s.people["p1"].engagement)
    assert levels[0] == "engaging" and levels[-1] == "engaged"
    for k in range(30, 60):
        s = a.update(0.1 * k, ROBOT, [Observation("p1", 1.0, 0.0, 0.0)])  # looks away
        levels.append(s.people["p1"].engagement)
    assert "disengaging" in levels[30:] and levels[-1] == "disengaged"
    assert levels.index("disengaging") < len(levels) - 1 - levels[::-1].index("disengaged")


def test_departure_is_debounced_and_bad_data_is_not_used():
    a = SocialStateAnalyzer(SocialParams(departure_s=1.0))
    a.update(0.0, ROBOT, [facing_at("p1", 2.0)])
    s = a.update(0.5, ROBOT, [Observation("p1", math.nan, 0.0, 0.0)])
    assert s.people["p1"].present and s.people["p1"].x == 2.0  # kept, never replaced by NaN
    s = a.update(1.1, ROBOT, [])
    assert "p1" not in s.people
    s = a.update(1.2, (math.nan, 0.0, 0.0), [facing_at("p2", 1.0)])
    assert "p2" not in s.people  # no robot pose: no facts relative to it


def test_groups_keep_present_members_only():
    a = SocialStateAnalyzer()
    s = a.update(
        0.0,
        ROBOT,
        [facing_at("p2", 2.0, group="g1"), facing_at("p3", 2.5, 1.0, group="g1")],
        {"g1": ["p2", "p3", "p4"], "g2": ["p9"]},
    )
    assert s.groups == {"g1": ["p2", "p3"]}
    assert s.facts()["people"]["p2"]["group"] == "g1"


def test_diff_events():
    before = {
        "people": {"p1": {"wants_to_interact": False, "engagement": "engaging"}, "p2": {}},
        "groups": {"g1": ["p2", "p3"]},
    }
    after = {
        "people": {
            "p1": {"wants_to_interact": True, "reason": "r", "engagement": "engaged"},
            "p3": {"engagement": "unknown"},
        },
        "groups": {"g2": ["p1", "p3"]},
    }
    events = [(e.name, dict(e.data)) for e in diff_events(before, after)]
    assert events == [
        ("person_arrived", {"person": "p3"}),
        ("person_left", {"person": "p2"}),
        ("wants_to_interact", {"person": "p1", "reason": "r"}),
        ("engagement", {"person": "p1", "level": "engaged"}),
        ("group_formed", {"group": "g2", "members": ["p1", "p3"]}),
        ("group_dissolved", {"group": "g1", "members": ["p2", "p3"]}),
    ]


@pytest.mark.parametrize(
    "bad, message",
    [
        (
            {"interact_distance_m": -1.0},
            r"social_state.interact_distance_m: -1.0 must be a finite number > 0",
        ),
        ({"window_s": float("nan")}, r"window_s: nan"),
        (
            {"engaging_threshold": 0.6},
            r"engaging_threshold \(0.6\) must be below engaged_threshold",
        ),
    ],
)
def test_params_are_validated(bad, message):
    with pytest.raises(ValueError, match=message):
        SocialParams(**bad)
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) \['speed'\]"):
        SocialParams.from_dict({"speed": 1})


class ConstantIntent:
    """A stand-in for a learned estimator: everyone wants to interact."""

    def __init__(self, params: SocialParams) -> None:
        self.params = params

    def update(self, t: float, facts) -> tuple[bool, str]:  # noqa: ANN001
        return True, "the model says so"

    def forget(self, pid: str) -> None:
        pass


def test_a_learned_estimator_replaces_the_geometric_one_by_name() -> None:
    params = SocialParams()
    intent = load_estimator(f"{__name__}:ConstantIntent", params, "intent_estimator")
    assert isinstance(intent, ConstantIntent) and intent.params is params
    analyzer = SocialStateAnalyzer(params, intent=intent)
    far = Observation("p1", 5.0, 0.0, math.pi, vx=-1.0)  # far, walking: geometric says no
    state = analyzer.update(0.0, (0.0, 0.0, 0.0), [far])
    assert state.people["p1"].wants_to_interact and state.people["p1"].reason == "the model says so"


class NoMethods:
    def __init__(self, params: SocialParams) -> None:
        pass


@pytest.mark.parametrize(
    ("spec", "why"),
    [
        ("no_colon", "is not 'module:Class'"),
        ("no_such_module_x:Cls", "cannot load"),
        ("math:NoSuchClass", "cannot load"),
        ("fractions:Fraction", "cannot build"),
        (f"{__name__}:NoMethods", "has no update() and forget()"),
    ],
)
def test_a_bad_estimator_name_is_a_clear_error(spec: str, why: str) -> None:
    with pytest.raises(ValueError, match=r"social_state\.intent_estimator: .*" + re.escape(why)):
        load_estimator(spec, SocialParams(), "intent_estimator")
