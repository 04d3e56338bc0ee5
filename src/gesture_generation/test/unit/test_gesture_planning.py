"""Approach from the current state, waypoint velocities, sampling and tracking."""

from __future__ import annotations

import numpy as np
import pytest
from gesture_generation.motions import MotionError, parse_motion
from gesture_generation.planning import (
    State,
    Tracker,
    TrackingTolerances,
    not_taken_up,
    plan_motion,
    pose_motion,
    waypoint_velocities,
)

NOD = parse_motion(
    "nod",
    {
        "joints": ["head_1_joint", "head_2_joint"],
        "points": [
            {"time_from_start": 0.0, "positions": [0.0, 0.0]},
            {"time_from_start": 1.0, "positions": [0.0, 0.3]},
            {"time_from_start": 2.0, "positions": [0.0, 0.0]},
        ],
    },
)


def test_approach_time_from_distance_and_speed(model) -> None:
    plan = plan_motion(
        NOD,
        {"head_1_joint": 1.0, "head_2_joint": 0.0},
        model,
        approach_speed_radps=0.5,
        approach_min_s=0.5,
    )
    assert plan.approach_s == pytest.approx(2.0)  # 1 rad at 0.5 rad/s
    np.testing.assert_allclose(plan.times, [0.0, 2.0, 3.0, 4.0])
    np.testing.assert_allclose(plan.positions[0], [1.0, 0.0])
    np.testing.assert_allclose(plan.sample(0.0), [1.0, 0.0])
    np.testing.assert_allclose(plan.sample(3.0), [0.0, 0.3])
    np.testing.assert_allclose(plan.sample(99.0), [0.0, 0.0])


def test_already_there_still_takes_the_minimum_approach(model) -> None:
    plan = plan_motion(NOD, {"head_1_joint": 0.0, "head_2_joint": 0.0}, model, approach_min_s=0.5)
    assert plan.approach_s == pytest.approx(0.5)


def test_late_first_point_keeps_its_time_unless_too_fast(model) -> None:
    late = parse_motion(
        "late",
        {"joints": ["head_1_joint"], "points": [{"time_from_start": 0.75, "positions": [0.3]}]},
    )
    assert plan_motion(late, {"head_1_joint": 0.0}, model).approach_s == pytest.approx(0.75)
    # 2.4 rad in 0.75 s would need 3.2 rad/s > 3.0: the approach takes longer
    far = plan_motion(late, {"head_1_joint": -1.3 - 0.8}, model)
    assert far.approach_s == pytest.approx(abs(0.3 + 2.1) / 3.0)


def test_missing_joint_state_is_an_error(model) -> None:
    with pytest.raises(MotionError, match=r"no current position for head_2_joint"):
        plan_motion(NOD, {"head_1_joint": 0.0}, model)


def test_waypoint_velocities_zero_at_turns_and_ends() -> None:
    times = np.array([0.0, 1.0, 2.0, 3.0])
    pos = np.array([[0.0], [1.0], [3.0], [2.0]])
    vel = waypoint_velocities(times, pos)
    np.testing.assert_allclose(vel[:, 0], [0.0, 1.5, 0.0, 0.0])


def test_split_by_controller_and_unknown_joint(model) -> None:
    plan = plan_motion(NOD, {"head_1_joint": 0.0, "head_2_joint": 0.0}, model)
    groups = {"head_controller": ["head_1_joint", "head_2_joint"], "arm": ["arm_left_1_joint"]}
    assert plan.split(groups) == {"head_controller": [0, 1]}
    with pytest.raises(MotionError, match=r"joint 'head_2_joint' is driven by none"):
        plan.split({"head_controller": ["head_1_joint"]})


def test_tracker_follows_progress_and_succeeds(model) -> None:
    plan = plan_motion(NOD, {"head_1_joint": 0.0, "head_2_joint": 0.0}, model)
    tracker = Tracker(plan, TrackingTolerances())
    progress = []
    for t in np.arange(0.0, plan.duration_s, 0.1):
        status = tracker.update(t, plan.sample(t))
        assert status.state is State.RUNNING
        progress.append(status.progress)
    assert np.all(np.diff(progress) >= 0)
    assert progress[len(progress) // 2] == pytest.approx(0.5, abs=0.05)
    assert tracker.update(plan.duration_s + 0.05, plan.goal).state is State.SUCCEEDED


def test_tracker_progress_stalls_when_the_robot_does_not_move(model) -> None:
    plan = plan_motion(NOD, {"head_1_joint": 0.5, "head_2_joint": 0.0}, model)
    tracker = Tracker(plan, TrackingTolerances(path_rad=0.0))
    start = plan.positions[0]
    status = tracker.update(1.0, start)
    assert status.state is State.RUNNING and status.progress < 0.1


def test_tracker_goal_not_reached_names_the_joint(model) -> None:
    plan = plan_motion(NOD, {"head_1_joint": 0.0, "head_2_joint": 0.0}, model)
    tracker = Tracker(plan, TrackingTolerances(path_rad=0.0, goal_time_s=1.0))
    off = plan.goal + np.array([0.0, 0.2])
    assert tracker.update(plan.duration_s + 0.5, off).state is State.RUNNING
    status = tracker.update(plan.duration_s + 1.1, off)
    assert status.state is State.GOAL_NOT_REACHED
    assert "joint 'head_2_joint' ended 0.200 rad from its goal" in status.message


def test_tracker_path_error(model) -> None:
    plan = plan_motion(NOD, {"head_1_joint": 0.0, "head_2_joint": 0.0}, model)
    tracker = Tracker(plan, TrackingTolerances(path_rad=0.1))
    status = tracker.update(1.0, plan.sample(1.0) + np.array([0.5, 0.0]))
    assert status.state is State.PATH_ERROR
    assert "joint 'head_1_joint' is 0.500 rad off the trajectory" in status.message


def test_pose_motion_and_bad_tolerances() -> None:
    motion = pose_motion("rest", {"head_1_joint": 0.1})
    assert motion.joints == ("head_1_joint",) and motion.duration_s == 0.0
    with pytest.raises(ValueError, match="goal_rad=0"):
        TrackingTolerances(goal_rad=0)


def test_a_controller_whose_joints_do_not_start_is_named(model) -> None:
    plan = plan_motion(NOD, {"head_1_joint": 0.0, "head_2_joint": 0.0}, model)
    columns = {"head_controller": [0, 1], "other_controller": []}
    start = plan.positions[0]
    half = plan.approach_s + 0.5  # head_2_joint planned 0.15 rad along
    assert not_taken_up(plan, columns, half, start, 0.05) == ["head_controller"]
    assert not_taken_up(plan, columns, half, start + [0.0, 0.006], 0.05) == []  # it started
    assert not_taken_up(plan, columns, plan.approach_s + 0.05, start, 0.05) == []  # too early
    assert not_taken_up(plan, columns, half, start, 0.0) == []  # off
    with pytest.raises(ValueError, match="takeup_rad=-0.1 must be >= 0"):
        TrackingTolerances(takeup_rad=-0.1)
