"""JointGroupSim: interpolation from the current state, position and velocity limits, errors."""

import math

import numpy as np
import pytest
from ari_fake_robot.joints import JointGroupSim, StaleTrajectory, TrajectoryError

DT = 0.02


@pytest.fixture()
def head(model) -> JointGroupSim:
    return JointGroupSim(model, model.joints_of_group("head_"))


def run(group: JointGroupSim, t0: float, t1: float, record=None) -> float:
    t = t0
    while t < t1 - 1e-9:
        t += DT
        group.step(t, DT)
        if record is not None:
            record(t, group.positions.copy())
    return t


def test_linear_interpolation_from_current_state(head):
    head.set_goal(0.0, ["head_1_joint"], [(1.0, [0.5])])
    samples = []
    run(head, 0.0, 1.2, lambda t, p: samples.append((t, p[0])))
    half = min(samples, key=lambda s: abs(s[0] - 0.5))
    assert half[1] == pytest.approx(0.25, abs=0.011)
    assert head.position("head_1_joint") == pytest.approx(0.5)
    assert head.position("head_2_joint") == 0.0 and not head.active


def test_positions_beyond_limits_are_clamped_and_reported(head, model):
    report = head.set_goal(0.0, ["head_1_joint", "head_2_joint"], [(2.0, [2.5, -1.0])])
    assert any("head_1_joint: 2.500 clamped to its upper limit 1.309" in w
               for w in report.warnings)
    assert any("head_2_joint" in w and "lower limit" in w for w in report.warnings)
    run(head, 0.0, 2.5)
    assert head.position("head_1_joint") == pytest.approx(model.joint("head_1_joint").upper)
    assert head.position("head_2_joint") == pytest.approx(model.joint("head_2_joint").lower)


def test_velocity_is_saturated_and_a_too_fast_goal_reported(head, model):
    limit = model.joint("head_1_joint").max_velocity
    report = head.set_goal(0.0, ["head_1_joint"], [(0.1, [1.2])])
    assert any("above its limit" in w for w in report.warnings)
    speeds = []
    run(head, 0.0, 1.0, lambda t, p: speeds.append(abs(head.velocities[0])))
    assert max(speeds) <= limit + 1e-9
    assert max(speeds) == pytest.approx(limit)
    assert head.position("head_1_joint") == pytest.approx(1.2)


def test_multi_point_and_delayed_start(model):
    arm = JointGroupSim(model, model.joints_of_group("arm_left_"))
    start = arm.positions.copy()
    assert np.all(start >= arm.lower) and np.all(start <= arm.upper)
    arm.set_goal(0.0, ["arm_left_1_joint"], [(0.5, [0.5]), (1.0, [0.0])], start_s=0.5)
    values = {}
    run(arm, 0.0, 2.0, lambda t, p: values.__setitem__(round(t, 2), p[0]))
    assert values[0.4] == pytest.approx(start[0])    # holds until the start stamp
    assert values[1.0] == pytest.approx(0.5, abs=1e-6)
    assert values[1.5] == pytest.approx(0.0, abs=1e-6)


def test_new_goal_replaces_old_smoothly(head):
    head.set_goal(0.0, ["head_1_joint"], [(1.0, [1.0])])
    t = run(head, 0.0, 0.5)
    here = head.position("head_1_joint")
    head.set_goal(t, ["head_1_joint"], [(1.0, [-0.5])])
    head.step(t + DT, DT)
    assert abs(head.position("head_1_joint") - here) < 0.05


@pytest.mark.parametrize("names, points, message", [
    (["head_1_joint"], [], "no points"),
    ([], [(1.0, [])], "names no joints"),
    (["neck_joint"], [(1.0, [0.0])], "unknown joint 'neck_joint'.*head_1_joint, head_2_joint"),
    (["arm_left_1_joint"], [(1.0, [0.0])], "unknown joint 'arm_left_1_joint' for this"),
    (["head_1_joint", "head_1_joint"], [(1.0, [0.0, 0.0])], "repeat"),
    (["head_1_joint"], [(1.0, [0.0, 1.0])], "point 0 has 2 positions for 1 joints"),
    (["head_1_joint"], [(1.0, [math.nan])], "non-finite"),
    (["head_1_joint"], [(1.0, [0.1]), (0.5, [0.2])], "point 1: time_from_start 0.500"),
    (["head_1_joint"], [(1.0, [0.1]), (1.0, [0.2])], "later than the previous"),
    (["head_1_joint"], [(-1.0, [0.1])], "must be >= 0"),
])
def test_malformed_goals_are_refused_and_leave_the_motion(head, names, points, message):
    head.set_goal(0.0, ["head_1_joint"], [(1.0, [0.4])])
    with pytest.raises(TrajectoryError, match=message):
        head.set_goal(0.0, names, points)
    run(head, 0.0, 1.2)
    assert head.position("head_1_joint") == pytest.approx(0.4)


def test_a_command_stamped_before_the_executing_one_arrived_late_and_is_dropped(head):
    """A gaze command sent just before the gaze manager yielded the head can arrive after the
    gesture's trajectory (another connection): the older stamp loses, the gesture plays on."""
    head.set_goal(10.0, ["head_2_joint"], [(1.0, [0.3])], start_s=10.0)  # the gesture's
    with pytest.raises(StaleTrajectory, match="arrived late"):
        head.set_goal(10.01, ["head_1_joint"], [(0.2, [0.5])], start_s=9.99)  # gaze, sent before
    run(head, 10.0, 11.2)
    assert head.position("head_2_joint") == pytest.approx(0.3, abs=1e-3)
    assert head.position("head_1_joint") == pytest.approx(0.0, abs=1e-9)
    head.set_goal(11.3, ["head_1_joint"], [(0.2, [0.5])], start_s=9.99)  # the gesture has ended
    head.set_goal(11.31, ["head_1_joint"], [(0.2, [0.4])])  # unstamped: always taken
    head.set_goal(11.32, ["head_1_joint"], [(0.2, [0.3])], start_s=5.0)  # and after it, any
