"""spring_common.fuzz: every drawn message serialises, and the bad values do get drawn."""

import io
import math

import pytest
from geometry_msgs.msg import PoseStamped, Twist
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sensor_msgs.msg import JointState
from spring_common.fuzz import FuzzValues, draw, message_class, message_strategy
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory

from spring_nvb_msgs.msg import GestureActionGoal, NavigateActionGoal

CLASSES = [PoseStamped, Twist, JointState, JointTrajectory, String, NavigateActionGoal,
           GestureActionGoal]
VALUES = FuzzValues(ids=("p1", "g1", "wave"), frames=("map", "base_footprint"))
FAST = settings(max_examples=25, deadline=None, database=None,
                suppress_health_check=list(HealthCheck))


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c._type)
def test_every_drawn_message_serialises(cls):
    @FAST
    @given(message_strategy(cls, VALUES))
    def check(msg):
        assert isinstance(msg, cls)
        buff = io.BytesIO()
        msg.serialize(buff)  # what rospy.Publisher.publish does
        back = cls()
        back.deserialize(buff.getvalue())
        assert back._type == cls._type

    check()


def _drawn(strategy, n=150):
    # seeded: 150 unseeded draws missed "map" or "odomx" in 2 of 6 runs (the checks below are
    # about what the strategy can draw, not about luck)
    return draw(strategy, n, seed=0)


def test_the_bad_values_are_drawn():
    twists = _drawn(message_strategy(Twist, VALUES))
    numbers = [t.linear.x for t in twists]
    assert any(math.isnan(v) for v in numbers) and any(math.isinf(v) for v in numbers)
    assert any(abs(v) < 10.0 for v in numbers)  # and ordinary ones
    states = _drawn(message_strategy(JointState, VALUES))
    sizes = {len(s.position) for s in states}
    assert {0, VALUES.huge_array} <= sizes and sizes & set(range(1, VALUES.max_array + 1))
    frames = {s.header.frame_id for s in _drawn(message_strategy(PoseStamped, VALUES))}
    assert {"map", "odomx", ""} <= frames  # a valid frame, an unknown one, none
    stamps = [s.header.stamp.to_sec() for s in _drawn(message_strategy(PoseStamped, VALUES))]
    assert 0.0 in stamps and len(set(stamps)) > 10
    texts = {s.data for s in _drawn(message_strategy(String, VALUES))}
    assert "p1" in texts and any("<script>" in t for t in texts)
    assert any(any(ord(c) < 32 for c in t) for t in texts), "no control characters drawn"


def test_a_seed_draws_the_same_examples():
    def texts(seed):
        return [m.data for m in draw(message_strategy(String, VALUES), 30, seed=seed)]

    assert texts(3) == texts(3)
    assert texts(3) != texts(4)


def test_nested_types_resolve():
    assert message_class("Header")._type == "std_msgs/Header"
    assert message_class("geometry_msgs/Point")._type == "geometry_msgs/Point"
    goals = _drawn(message_strategy(NavigateActionGoal, VALUES), 30)
    assert {g.goal.target_id for g in goals} & {"p1", "g1", "wave"}
    lists = _drawn(st.lists(message_strategy(String, VALUES), max_size=2), 5)
    assert all(isinstance(x, list) for x in lists)
