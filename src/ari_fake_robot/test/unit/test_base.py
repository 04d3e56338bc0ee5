"""BaseSim: unicycle integration, limits, command timeout, wheel angles, collisions, odometry."""

import dataclasses
import math

import numpy as np
import pytest
from ari_fake_robot.base import (
    BaseSim,
    BaseSimConfig,
    StaticClearance,
    compose,
    integrate_unicycle,
    invert,
)
from spring_common.world import World


@pytest.fixture()
def config(model, limits) -> BaseSimConfig:
    return BaseSimConfig.from_model(model, limits)


def room(obstacles=()) -> World:
    return World.from_dict({
        "name": "t", "bounds": [-5, -5, 5, 5], "resolution": 0.05,
        "walls": [{"points": [[-5, -5], [5, -5], [5, 5], [-5, 5], [-5, -5]]}],
        "obstacles": list(obstacles), "robot": {"pose": [0, 0, 0]}})


def drive(base: BaseSim, v: float, w: float, seconds: float, t0: float = 0.0) -> float:
    """Commands (v, w) every 0.1 s (inside the timeout) for ``seconds``; returns the end time."""
    t = t0
    while t < t0 + seconds - 1e-9:
        base.command(t, v, w)
        t += 0.1
        base.advance_to(t)
    return t


def test_geometry_and_limits_come_from_description(config, model, limits):
    assert config.wheel_radius_m == model.wheel_radius_m
    assert config.wheel_separation_m == model.wheel_separation_m
    assert config.radius_m == model.base_radius_m
    assert config.limits is limits


def test_straight_line_accelerates_within_limit_then_cruises(config):
    base = BaseSim(config)
    drive(base, 0.5, 0.0, 0.2)
    # after 0.2 s at 1 m/s^2 the speed is 0.2 m/s, not yet the commanded 0.5
    assert base.velocity[0] == pytest.approx(0.2, abs=1e-9)
    drive(base, 0.5, 0.0, 1.8, t0=0.2)
    assert base.velocity[0] == pytest.approx(0.5)
    # ramp 0.5 s covers 0.125 m, then 1.5 s at 0.5 m/s
    assert base.pose[0] == pytest.approx(0.125 + 0.75, abs=0.011)
    assert base.pose[1] == pytest.approx(0.0) and base.pose[2] == pytest.approx(0.0)


def test_exact_arc_integration():
    pose = (1.0, 2.0, 0.3)
    v, w, dt = 0.4, 0.8, 0.02
    p = pose
    for _ in range(100):
        p = integrate_unicycle(p, v, w, dt)
    # a full step of 2 s along a circle of radius v/w, centred left of the start
    r = v / w
    cx, cy = pose[0] - r * math.sin(pose[2]), pose[1] + r * math.cos(pose[2])
    assert math.hypot(p[0] - cx, p[1] - cy) == pytest.approx(r, abs=1e-9)
    assert p[2] == pytest.approx(pose[2] + w * 2.0)
    assert integrate_unicycle(pose, v, w, 2.0) == pytest.approx(p, abs=1e-9)


def test_over_limit_commands_are_clamped(config, limits):
    base = BaseSim(config)
    assert base.command(0.0, 5.0, 9.0) == (limits.max_linear_mps, limits.max_angular_radps)
    assert base.command(0.0, -5.0, -9.0) == (limits.min_linear_mps, -limits.max_angular_radps)
    drive(base, 5.0, -9.0, 3.0)
    assert base.velocity == pytest.approx((limits.max_linear_mps, -limits.max_angular_radps))


def test_non_finite_command_is_refused_and_changes_nothing(config):
    base = BaseSim(config)
    base.command(0.0, 0.3, 0.0)
    with pytest.raises(ValueError, match="not finite"):
        base.command(0.05, float("nan"), 0.0)
    assert base.target == (0.3, 0.0)


def test_command_timeout_brakes_to_a_stop(config, limits):
    base = BaseSim(config)
    t = drive(base, 0.6, 0.0, 1.0)
    base.command(t, 0.6, 0.0)
    assert base.velocity[0] == pytest.approx(0.6)
    base.advance_to(t + limits.cmd_timeout_s - 0.05)   # still within the timeout
    assert base.velocity[0] == pytest.approx(0.6)
    base.advance_to(t + limits.cmd_timeout_s + 0.6 / limits.max_linear_accel_mps2 + 0.05)
    assert base.velocity == (0.0, 0.0)
    x = base.pose[0]
    base.advance_to(t + 3.0)
    assert base.pose[0] == x


def test_wheel_angles_match_motion(config):
    base = BaseSim(config)
    drive(base, 0.5, 0.0, 2.0)
    left, right = base.wheel_positions
    assert left == pytest.approx(right)
    assert left * config.wheel_radius_m == pytest.approx(base.pose[0])
    base2 = BaseSim(config)
    drive(base2, 0.0, 1.0, 2.0)
    left, right = base2.wheel_positions
    assert left == pytest.approx(-right)
    turned = base2.odom_pose[2]
    wheel_turn = (right - left) * config.wheel_radius_m / config.wheel_separation_m
    assert wheel_turn == pytest.approx(math.atan2(math.sin(turned), math.cos(turned))
                                       + (2 * math.pi if turned < 0 else 0), abs=1e-6)
    assert base2.pose[:2] == pytest.approx((0.0, 0.0))


def test_collision_with_furniture_is_refused_and_reported(config):
    world = room([{"name": "box", "polygon": [[1.0, -1], [2, -1], [2, 1], [1, 1]]}])
    base = BaseSim(config, clearance=StaticClearance(world.occupancy()))
    hits = []
    t = 0.0
    for _ in range(60):
        base.command(t, 0.5, 0.0)
        t += 0.1
        hits += base.advance_to(t)
    assert hits, "driving into the box must be reported"
    assert hits[0].obstacle == "static" and "wall or furniture" in hits[0].describe()
    # stopped at the box: the disc does not enter it, and stops within a map cell of it
    assert base.pose[0] + config.radius_m <= 1.0 + 1e-6
    assert base.pose[0] + config.radius_m >= 1.0 - world.resolution_m
    assert base.velocity == (0.0, 0.0)
    # turning in place and backing off stay allowed
    drive(base, 0.0, 1.0, 1.0, t0=t)
    assert abs(base.pose[2]) > 0.5
    x = base.pose[0]
    base.pose = (x, 0.0, 0.0)
    drive(base, -0.2, 0.0, 1.0, t0=t + 1.0)
    assert base.pose[0] < x - 0.1


def test_collision_with_a_person_names_them(config):
    base = BaseSim(config, clearance=StaticClearance(room().occupancy()))
    base.set_people(np.array([[1.5, 0.0], [0.0, 3.0]]), np.array([0.25, 0.25]), ["p1", "p2"])
    hits = []
    t = 0.0
    for _ in range(40):
        base.command(t, 0.5, 0.0)
        t += 0.1
        hits += base.advance_to(t)
    assert hits and hits[-1].obstacle == "p1"
    assert base.pose[0] == pytest.approx(1.5 - 0.25 - config.radius_m, abs=0.02)
    # p1 steps closer, into the base's disc: the base may still turn in place (the gap stays)
    x = base.pose[0]
    base.set_people(np.array([[x + 0.4, 0.0]]), np.array([0.25]), ["p1"])
    drive(base, 0.0, 1.0, 1.0, t0=t)
    assert abs(base.pose[2]) > 0.5 and base.pose[0] == pytest.approx(x)


def test_odometry_is_exact_without_noise_and_drifts_with_it(model, limits):
    exact = BaseSim(BaseSimConfig.from_model(model, limits), pose=(1.0, -2.0, 0.5))
    noisy = BaseSim(BaseSimConfig.from_model(model, limits, odom_noise_linear=0.1,
                                             odom_noise_angular=0.1),
                    pose=(1.0, -2.0, 0.5), rng=np.random.default_rng(3))
    for base in (exact, noisy):
        drive(base, 0.5, 0.4, 4.0)
    assert exact.pose == pytest.approx(noisy.pose)
    assert exact.map_to_odom == pytest.approx((1.0, -2.0, 0.5), abs=1e-9)
    assert compose(exact.map_to_odom, exact.odom_pose) == pytest.approx(exact.pose)
    assert compose(noisy.map_to_odom, noisy.odom_pose) == pytest.approx(noisy.pose)
    drift = np.subtract(noisy.map_to_odom, exact.map_to_odom)
    assert np.abs(drift).max() > 1e-3


def test_static_clearance_is_exact_near_obstacles():
    world = room([{"name": "box", "polygon": [[1.0, -1], [2, -1], [2, 1], [1, 1]]}])
    clearance = StaticClearance(world.occupancy())
    res = world.resolution_m
    for x in (0.6, 0.73, 0.81, 0.9):
        # the box's cells start at most 0.7 cell before its face (conservative rasterisation)
        assert 1.0 - x - res <= clearance.distance(x, 0.0) <= 1.0 - x + 1e-9
    assert clearance.distance(1.5, 0.0) == 0.0
    assert clearance.distance(-9.0, 0.0) == 0.0          # off the map
    assert clearance.distance(-2.0, 0.0) > 1.5


def test_pose_algebra():
    a = (1.0, 2.0, 0.7)
    assert compose(a, invert(a)) == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)


def test_advance_skips_long_gaps(config):
    base = BaseSim(config)
    base.advance_to(100.0)
    assert base.t_s == pytest.approx(100.0, abs=config.dt_s)


@pytest.mark.parametrize("name, value", [("radius_m", 0.0), ("rate_hz", float("nan")),
                                         ("odom_noise_linear", -0.1)])
def test_config_validation(config, name, value):
    with pytest.raises(ValueError, match=name):
        dataclasses.replace(config, **{name: value})
