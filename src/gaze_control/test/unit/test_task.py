"""The LookAt goal lifecycle on a simulated head: how each kind of goal ends."""

import math

import numpy as np
import pytest
from gaze_control.control import HeadCommand, SimulatedHead
from gaze_control.task import GoalSpec, LookAtTask, Status, TargetType, TaskConfig, validate_goal

DT = 0.05


def run_task(kin, controller, goal, target_of_t, max_s=10.0, preempt_at=None, head=None):
    """Ticks the task until it ends; returns (outcome, head, feedback errors)."""
    head = head or SimulatedHead(kin)
    task = LookAtTask(goal, controller, TaskConfig(), start_s=0.0)
    feedback = []
    for k in range(1, int(max_s / DT)):
        t = k * DT
        if preempt_at is not None and t >= preempt_at:
            return task.preempt(t), head, feedback
        tick = task.tick(t, target_of_t(t), head.angles, DT)
        feedback.append((tick.pan_error, tick.tilt_error))
        if tick.command is not None:
            head.command(tick.command)
        head.advance(DT)
        if tick.outcome is not None:
            return tick.outcome, head, feedback
    raise AssertionError("the task never ended")


def point_goal(**kw):
    return GoalSpec(target_type=TargetType.POINT, frame_id="base_footprint", **kw)


def test_point_to_the_left_succeeds_within_tolerance(kin, controller):
    target = np.array([1.0, 1.5, 1.3])
    out, head, feedback = run_task(kin, controller, point_goal(timeout_s=5.0), lambda t: target)
    assert out.status == Status.SUCCEEDED, out
    assert max(abs(out.pan_error), abs(out.tilt_error)) < math.radians(2.0)
    assert "looking at point" in out.message
    assert 0.0 < out.duration_s < 5.0
    assert head.pan > math.radians(50)
    # feedback reports the shrinking error
    assert abs(feedback[0][0]) > abs(feedback[-1][0])


def test_target_behind_ends_out_of_range_at_the_limit(kin, controller):
    out, head, _ = run_task(kin, controller, point_goal(timeout_s=5.0),
                            lambda t: np.array([-2.0, 0.5, 1.5]))
    assert out.status == Status.OUT_OF_RANGE, out
    assert head.pan == pytest.approx(kin.pan.upper, abs=math.radians(1.5))
    assert "beyond the pan limit 75.0 deg" in out.message
    assert out.pan_error > math.radians(60)  # what is left to the target


def test_unreachable_alignment_times_out(kin, controller):
    # far to the right in 0.3 s: the head cannot get there at its velocity limit
    out, _, _ = run_task(kin, controller, point_goal(timeout_s=0.3),
                         lambda t: np.array([0.2, -2.0, 1.5]))
    assert out.status == Status.TIMED_OUT, out
    assert "after 0.3 s" in out.message and out.pan_error < -0.5


def test_track_goal_keeps_looking_until_its_timeout(kin, controller):
    # a walker passing 2 m in front at 1 m/s
    def walker(t):
        return np.array([2.0, -2.0 + 1.0 * t, 1.6])

    out, head, feedback = run_task(kin, controller,
                                   GoalSpec(TargetType.PERSON, "p1", track=True, timeout_s=3.0),
                                   walker)
    assert out.status == Status.SUCCEEDED, out
    assert out.duration_s == pytest.approx(3.0, abs=DT)
    assert "tracked person 'p1' for 3.0 s" in out.message
    settled = [abs(e[0]) for e in feedback[20:]]
    assert max(settled) < math.radians(2.0), math.degrees(max(settled))


def test_track_goal_ends_by_preemption(kin, controller):
    out, _, _ = run_task(kin, controller, GoalSpec(TargetType.PERSON, "p1", track=True),
                         lambda t: np.array([2.0, 0.0, 1.6]), preempt_at=1.0)
    assert out.status == Status.PREEMPTED and "preempted" in out.message
    assert out.duration_s == pytest.approx(1.0)


def test_target_unavailable_for_too_long_is_lost(kin, controller):
    out, _, _ = run_task(kin, controller, GoalSpec(TargetType.PERSON, "p1", track=True),
                         lambda t: np.array([2.0, 1.0, 1.6]) if t < 1.0 else None)
    assert out.status == Status.TARGET_LOST, out
    assert "lost person 'p1'" in out.message
    assert out.duration_s == pytest.approx(1.0 + TaskConfig().lost_timeout_s, abs=2 * DT)


def test_a_lost_target_is_looked_for_where_it_was_last_seen(kin, controller):
    """Seen straight ahead, then not; the robot turned, so where it was is now 37 deg left."""
    head = SimulatedHead(kin)
    task = LookAtTask(GoalSpec(TargetType.PERSON, "p1", track=True), controller, TaskConfig(), 0.0)
    remembered = np.array([2.0, 1.5, 1.6])
    for k in range(1, 100):
        t = k * DT
        seen = np.array([2.0, 0.0, 1.6]) if t < 0.2 else None
        tick = task.tick(t, seen, head.angles, DT, None if seen is not None else remembered)
        if tick.command is not None:
            head.command(tick.command)
        head.advance(DT)
        if tick.outcome is not None:
            break
    assert tick.outcome.status == Status.TARGET_LOST, tick.outcome
    assert tick.outcome.duration_s == pytest.approx(0.2 + TaskConfig().lost_timeout_s, abs=2 * DT)
    assert head.pan == pytest.approx(math.atan2(1.5, 2.0), abs=math.radians(5))


def test_a_short_gap_in_the_target_is_bridged(kin, controller):
    def flicker(t):
        return None if 0.5 < t < 0.8 else np.array([2.0, 1.0, 1.6])

    out, _, _ = run_task(kin, controller, point_goal(), flicker)
    assert out.status == Status.SUCCEEDED, out


def test_target_too_close_counts_as_unavailable(kin, controller):
    eyes = kin.gaze_pose(0.0, 0.0)[:3, 3]
    out, _, _ = run_task(kin, controller, point_goal(), lambda t: eyes + [0.01, 0, 0])
    assert out.status == Status.TARGET_LOST and "closer than" in out.message


@pytest.mark.parametrize("goal, match", [
    (GoalSpec(7), "target_type 7 is not one of"),
    (GoalSpec(TargetType.POINT, point=(math.nan, 0.0, 1.0)), "not finite"),
    (GoalSpec(TargetType.PERSON, ""), "target_id is empty: a person goal"),
    (GoalSpec(TargetType.GROUP, "  "), "a group goal"),
    (GoalSpec(TargetType.POINT, timeout_s=-1.0), "timeout -1.0"),
    (GoalSpec(TargetType.POINT, timeout_s=math.inf), "timeout inf"),
])
def test_malformed_goals_are_explained(goal, match):
    reason = validate_goal(goal)
    assert reason is not None and match in reason, reason


def test_a_well_formed_goal_passes_validation():
    assert validate_goal(GoalSpec(TargetType.GROUP, "g1", track=True, timeout_s=3.0)) is None
    assert validate_goal(GoalSpec(TargetType.POINT, point=(1.0, 2.0, 1.0), frame_id="map")) is None


@pytest.mark.parametrize("kwargs, match", [
    (dict(tolerance_rad=0.0), "tolerance_rad"),
    (dict(settle_ticks=0), "settle_ticks"),
    (dict(lost_timeout_s=math.nan), "lost_timeout_s"),
])
def test_bad_task_config_is_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        TaskConfig(**kwargs)


HELD = "head held by gesture (/gesture_server: gesture 'nod')"


def run_held(kin, controller, goal, target_of_t, held_of_t, max_s=10.0, moved_by_gesture=None):
    """Like run_task, with ``held_of_t(t)`` saying whether a gesture holds the head; while it
    does the head is moved by ``moved_by_gesture`` (a HeadCommand) if given, as a gesture would.
    Returns (outcome, head, [(t, tick)])."""
    head = SimulatedHead(kin)
    task = LookAtTask(goal, controller, TaskConfig(), start_s=0.0)
    ticks = []
    for k in range(1, int(max_s / DT)):
        t = k * DT
        held = held_of_t(t)
        tick = task.tick(t, target_of_t(t), head.angles, DT, held_by=HELD if held else "")
        ticks.append((t, tick))
        if held and moved_by_gesture is not None:
            head.command(moved_by_gesture)
        elif tick.command is not None:
            head.command(tick.command)
        head.advance(DT)
        if tick.outcome is not None:
            return tick.outcome, head, ticks
    raise AssertionError("the task never ended")


def test_a_held_head_gets_no_command_and_the_goal_resumes_after(kin, controller):
    target = np.array([1.0, 1.5, 1.3])
    # held from 0.2 s to 2.0 s: the goal cannot settle meanwhile (not track: it would end)
    out, head, ticks = run_held(kin, controller, point_goal(timeout_s=8.0), lambda t: target,
                                lambda t: 0.2 <= t < 2.0)
    held = [tick for t, tick in ticks if 0.2 <= t < 2.0]
    assert held and all(tick.held and tick.command is None for tick in held)
    assert all(not tick.held for t, tick in ticks if t >= 2.0)
    assert out.status == Status.SUCCEEDED, out
    assert out.duration_s > 2.0  # it settled only after the hold
    assert head.pan > math.radians(50)


def test_the_errors_are_measured_while_held(kin, controller):
    # the gesture turns the head away (to pan -0.5): the feedback shows the growing error
    away = HeadCommand(-0.5, 0.0, 0.0, 0.0, 0.2)
    target = np.array([2.0, 0.0, 1.6])
    out, _, ticks = run_held(kin, controller, GoalSpec(TargetType.POINT, track=True,
                                                       timeout_s=6.0),
                             lambda t: target, lambda t: 1.0 <= t < 3.0, moved_by_gesture=away)
    assert out.status == Status.SUCCEEDED and "tracked point" in out.message, out
    late_held = [tick.pan_error for t, tick in ticks if 2.5 <= t < 3.0]
    assert min(late_held) > 0.4, late_held  # head at -0.5, target straight ahead
    assert abs(ticks[-1][1].pan_error) < math.radians(2.0)  # back on it at the end


def test_the_lost_timer_stands_still_while_held(kin, controller):
    # unavailable from 0.5 s on; held from 0.6 s to 3.0 s: lost 1 s after the hold, not at 1.5 s
    out, _, _ = run_held(kin, controller, GoalSpec(TargetType.PERSON, "p1", track=True),
                         lambda t: np.array([2.0, 1.0, 1.6]) if t < 0.5 else None,
                         lambda t: 0.6 <= t < 3.0)
    assert out.status == Status.TARGET_LOST, out
    expected = 0.5 + TaskConfig().lost_timeout_s + (3.0 - 0.6)
    assert out.duration_s == pytest.approx(expected, abs=3 * DT)


def test_the_goal_timeout_counts_while_held(kin, controller):
    target = np.array([1.0, 1.5, 1.3])
    out, _, _ = run_held(kin, controller, point_goal(timeout_s=1.0), lambda t: target,
                         lambda t: t >= 0.1)
    assert out.status == Status.TIMED_OUT, out
    assert out.duration_s == pytest.approx(1.0, abs=DT)
    assert HELD in out.message and "held 0.9 s in all" in out.message, out.message
    track = GoalSpec(TargetType.POINT, track=True, timeout_s=1.0)
    out, _, _ = run_held(kin, controller, track, lambda t: target, lambda t: t >= 0.5)
    assert out.status == Status.SUCCEEDED and HELD in out.message, out
