"""PID convergence and limits on a simulated head (the fake ARI's controller in small)."""

import math

import pytest
from gaze_control.control import (
    ControllerConfig,
    HeadController,
    Pid,
    PidGains,
    SimulatedHead,
)
from gaze_control.geometry import HeadAngles

DT = 0.05


def run(controller, head, ideal_of_t, seconds, dt=DT):
    """Closed loop for ``seconds`` of simulated time; returns (commands, errors per tick)."""
    commands, errors = [], []
    for k in range(int(seconds / dt)):
        ideal = ideal_of_t(k * dt)
        cmd = controller.step(ideal, head.angles, dt)
        commands.append(cmd)
        head.command(cmd)
        head.advance(dt)
        errors.append((ideal.pan - head.pan, ideal.tilt - head.tilt))
    return commands, errors


def assert_within_limits(kin, controller, commands):
    for c in commands:
        assert kin.pan.within(c.pan) and kin.tilt.within(c.tilt), c
        assert abs(c.pan_velocity) <= controller.max_pan_velocity + 1e-9, c
        assert abs(c.tilt_velocity) <= controller.max_tilt_velocity + 1e-9, c
        assert controller.max_pan_velocity <= kin.pan.max_velocity


def test_converges_to_a_reachable_pose(kin, controller):
    head = SimulatedHead(kin)
    goal = HeadAngles(math.radians(40), math.radians(10))
    commands, errors = run(controller, head, lambda t: goal, 3.0)
    assert max(abs(e) for e in errors[-1]) < math.radians(0.5), errors[-1]
    assert_within_limits(kin, controller, commands)
    # the integral zone keeps the overshoot well inside the alignment tolerance
    assert max(goal.pan - e[0] for e in errors) < goal.pan + math.radians(0.3)


def test_saturates_at_the_velocity_limit_on_a_large_step(kin, controller):
    head = SimulatedHead(kin)
    commands, _ = run(controller, head, lambda t: HeadAngles(math.radians(70), 0.0), 0.5)
    assert max(abs(c.pan_velocity) for c in commands) == pytest.approx(controller.max_pan_velocity)
    assert_within_limits(kin, controller, commands)


def test_target_beyond_the_range_holds_the_nearest_limit(kin, controller):
    head = SimulatedHead(kin)
    ideal = HeadAngles(math.radians(150), math.radians(-40))  # up-left behind
    commands, _ = run(controller, head, lambda t: ideal, 3.0)
    assert head.pan == pytest.approx(kin.pan.upper, abs=1e-3)
    assert head.tilt == pytest.approx(kin.tilt.lower, abs=1e-3)
    assert_within_limits(kin, controller, commands)


def test_target_behind_keeps_the_side_the_head_is_on(kin, controller):
    head = SimulatedHead(kin, pan=-0.5)
    # the target crosses straight behind (pan flips from +179 to -179 deg and back)
    commands, _ = run(controller, head,
                      lambda t: HeadAngles(math.radians(-179 if int(t / 0.2) % 2 else 179), 0.0),
                      2.0)
    assert head.pan == pytest.approx(kin.pan.lower, abs=1e-3)
    assert all(c.pan <= -0.5 + 1e-9 for c in commands)


@pytest.mark.parametrize("feedforward, bound_deg", [(1.0, 1.0), (0.0, 10.0)])
def test_tracks_a_moving_target(kin, model, feedforward, bound_deg):
    controller = HeadController(kin, ControllerConfig(feedforward=feedforward))
    head = SimulatedHead(kin, pan=math.radians(-40))
    rate = 0.5  # rad/s, a walker 2 m away at 1 m/s
    _, errors = run(controller, head, lambda t: HeadAngles(math.radians(-40) + rate * t, 0.0), 2.5)
    steady = [abs(e[0]) for e in errors[20:]]
    assert max(steady) < math.radians(bound_deg), math.degrees(max(steady))


def test_feedforward_reduces_the_tracking_lag(kin):
    lags = []
    for ff in (0.0, 0.8):
        controller = HeadController(kin, ControllerConfig(feedforward=ff,))
        head = SimulatedHead(kin, pan=math.radians(-40))
        _, errors = run(controller, head, lambda t: HeadAngles(math.radians(-40) + 0.5 * t, 0.0),
                        2.0)
        lags.append(abs(errors[-1][0]))
    assert lags[1] < 0.5 * lags[0], lags


def test_hold_stops_the_head_where_it_is(kin, controller):
    head = SimulatedHead(kin)
    run(controller, head, lambda t: HeadAngles(1.0, 0.0), 0.3)
    moving_at = head.pan
    head.command(controller.hold(head.angles))
    for _ in range(10):
        head.advance(DT)
    assert head.pan == pytest.approx(moving_at, abs=0.1)  # one delayed tick of motion at most
    assert head.pan < 0.9


def test_pid_integral_does_not_wind_up_while_saturated():
    pid = Pid(PidGains(kp=1.0, ki=1.0, kd=0.0, i_limit_radps=10.0, i_zone_rad=5.0), out_limit=0.5)
    for _ in range(100):
        assert pid.update(2.0, 0.05) == pytest.approx(0.5)
    # error gone: without anti-windup the stored integral would keep pushing (10 s * 2 rad)
    assert abs(pid.update(0.0, 0.05)) < 0.05


def test_pid_integral_removes_a_constant_disturbance():
    pid = Pid(PidGains(kp=2.0, ki=1.0, kd=0.0, i_limit_radps=1.0, i_zone_rad=0.5), out_limit=5.0)
    q = 0.0
    for _ in range(400):  # plant: q' = u - 0.2 (a constant drag)
        q += (pid.update(1.0 - q, 0.05) - 0.2) * 0.05
    assert q == pytest.approx(1.0, abs=0.01)


@pytest.mark.parametrize("kwargs, match", [
    (dict(velocity_scale=0.0), "velocity_scale"),
    (dict(velocity_scale=1.5), "velocity_scale"),
    (dict(horizon_s=math.nan), "horizon_s"),
    (dict(feedforward=2.0), "feedforward"),
])
def test_bad_controller_config_is_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ControllerConfig(**kwargs)


@pytest.mark.parametrize("kwargs, match", [
    (dict(kp=0.0), "pid.kp.*must be > 0"),
    (dict(ki=-1.0), "pid.ki"),
    (dict(kd=math.inf), "pid.kd"),
])
def test_bad_gains_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        PidGains(**kwargs)
