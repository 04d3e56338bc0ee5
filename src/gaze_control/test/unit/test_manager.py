"""The eyes-then-head policy of the gaze manager, with instant eyes and a simulated head."""

import math

import numpy as np
import pytest
from gaze_control.control import ControllerConfig, HeadController, PidGains, SimulatedHead
from gaze_control.manager import GazeManager, ManagerConfig, ManagerState

DT = 0.05


def point_at(kin, yaw_deg, distance=2.0):
    """A point at eye height, ``yaw_deg`` to the left of the robot's front."""
    eyes = kin.gaze_pose(0.0, 0.0)[:3, 3]
    a = math.radians(yaw_deg)
    return eyes + distance * np.array([math.cos(a), math.sin(a), 0.0])


@pytest.fixture
def manager(kin):
    gains = PidGains(kp=3.0, ki=0.0)
    controller = HeadController(kin, ControllerConfig(pan=gains, tilt=gains, feedforward=0.0))
    return GazeManager(ManagerConfig(), controller)


def run(manager, kin, target, seconds, head_free=lambda t: True):
    """Eyes fixed on ``target``; returns the head and the (time, state, commanded) log."""
    head = SimulatedHead(kin)
    log = []
    for k in range(int(seconds / DT)):
        t = k * DT
        tick = manager.tick(t, target, head.angles, DT, head_free(t))
        log.append((t, tick.state, tick.command is not None))
        head.command(tick.command)
        head.advance(DT)
    return head, log


def test_a_small_shift_moves_only_the_eyes(manager, kin):
    head, log = run(manager, kin, point_at(kin, 5.0), 3.0)
    assert not any(commanded for _, _, commanded in log)
    assert head.pan == 0.0 and {s for _, s, _ in log} == {ManagerState.IDLE}


def test_a_medium_shift_moves_the_head_after_the_delay(manager, kin):
    target = point_at(kin, 15.0)
    head, log = run(manager, kin, target, 4.0)
    first = next(t for t, _, commanded in log if commanded)
    assert first == pytest.approx(manager.config.follow_delay_s, abs=DT)
    assert all(s == ManagerState.WAITING for t, s, _ in log[1:] if t < first)
    assert head.pan == pytest.approx(kin.solve(target).pan,
                                     abs=manager.config.recenter_tolerance_rad)
    assert log[-1][1] == ManagerState.IDLE and not log[-1][2]  # eyes centred, head left alone


def test_a_large_shift_moves_the_head_at_once(manager, kin):
    target = point_at(kin, 50.0)
    head, log = run(manager, kin, target, 4.0)
    assert log[0][2] and log[0][1] == ManagerState.FOLLOWING
    assert head.pan == pytest.approx(kin.solve(target).pan,
                                     abs=manager.config.recenter_tolerance_rad)
    assert manager.eye_offset(target, head.angles) < manager.config.recenter_tolerance_rad


def test_a_target_beyond_the_head_range_stops_at_the_limit(manager, kin):
    head, log = run(manager, kin, point_at(kin, 120.0), 4.0)
    assert head.pan == pytest.approx(kin.pan.upper, abs=manager.config.recenter_tolerance_rad)
    assert not log[-1][2]


def test_it_yields_while_a_look_at_goal_owns_the_head(manager, kin):
    head, log = run(manager, kin, point_at(kin, 50.0), 3.0, head_free=lambda t: t >= 2.0)
    assert all(s == ManagerState.YIELDED and not c for t, s, c in log if t < 2.0)
    assert any(c for t, _, c in log if t >= 2.0)


def test_no_gaze_target_means_no_head_motion(manager, kin):
    head, log = run(manager, kin, None, 1.0)
    assert not any(c for _, _, c in log) and head.pan == 0.0


@pytest.mark.parametrize("kwargs, match", [
    (dict(follow_threshold_rad=0.5, eye_range_rad=0.3), "must not exceed eye_range_rad"),
    (dict(follow_delay_s=-1.0), "follow_delay_s"),
    (dict(recenter_tolerance_rad=0.2), "recenter_tolerance_rad"),
    (dict(eye_range_rad=2.0), "eye_range_rad"),
])
def test_bad_manager_config_is_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ManagerConfig(**kwargs)
