"""ConstantVelocityEstimator and TrackedPerson (ROS-free)."""

import math

import numpy as np
import pytest
from spring_common.people import (
    ConstantVelocityEstimator,
    Engagement,
    Posture,
    TrackedPerson,
    wrap_angle,
)


def test_constant_velocity_is_recovered():
    est = ConstantVelocityEstimator(window_s=1.0)
    for k in range(20):
        t = 0.05 * k
        est.add(t, 1.0 + 0.8 * t, -2.0 - 0.3 * t, 0.1 + 0.5 * t)
    vx, vy, om = est.velocity()
    assert vx == pytest.approx(0.8, abs=1e-9)
    assert vy == pytest.approx(-0.3, abs=1e-9)
    assert om == pytest.approx(0.5, abs=1e-9)


def test_fewer_than_two_samples_give_zero():
    est = ConstantVelocityEstimator()
    assert est.velocity() == (0.0, 0.0, 0.0)
    est.add(0.0, 1.0, 1.0, 0.0)
    assert est.velocity() == (0.0, 0.0, 0.0)


def test_repeated_and_non_finite_samples_are_ignored():
    est = ConstantVelocityEstimator(window_s=1.0)
    assert est.add(0.0, 0.0, 0.0, 0.0)
    assert est.add(0.1, 0.1, 0.0, 0.0)
    assert not est.add(0.1, 5.0, 5.0, 0.0), "same stamp must not be taken twice"
    assert not est.add(0.2, math.nan, 0.0, 0.0)
    assert not est.add(math.inf, 0.0, 0.0, 0.0)
    assert len(est) == 2
    assert est.velocity()[0] == pytest.approx(1.0)


def test_old_samples_leave_the_window():
    est = ConstantVelocityEstimator(window_s=0.5)
    for k in range(10):  # moving at 1 m/s for 1 s ...
        est.add(0.1 * k, 0.1 * k, 0.0, 0.0)
    for k in range(10, 20):  # ... then standing still
        est.add(0.1 * k, 0.9, 0.0, 0.0)
    assert est.velocity()[0] == pytest.approx(0.0, abs=1e-9)
    assert len(est) <= 6


def test_time_jump_back_resets():
    est = ConstantVelocityEstimator(window_s=0.5)
    for k in range(5):
        est.add(10.0 + 0.1 * k, 0.1 * k, 0.0, 0.0)
    assert est.add(0.0, 3.0, 3.0, 0.0)  # simulation restarted
    assert len(est) == 1
    assert est.velocity() == (0.0, 0.0, 0.0)


def test_yaw_is_unwrapped_across_pi():
    est = ConstantVelocityEstimator(window_s=1.0)
    for k in range(10):
        est.add(0.1 * k, 0.0, 0.0, wrap_angle(math.pi - 0.2 + 0.1 * k))
    assert est.velocity()[2] == pytest.approx(1.0, abs=1e-9)


def test_noisy_velocity_is_close():
    rng = np.random.default_rng(0)
    est = ConstantVelocityEstimator(window_s=1.0)
    for k in range(21):
        t = 0.05 * k
        est.add(t, 0.5 * t + rng.normal(0, 0.01), 0.0 + rng.normal(0, 0.01), 0.0)
    assert est.velocity()[0] == pytest.approx(0.5, abs=0.1)


@pytest.mark.parametrize("kwargs, field", [({"window_s": 0.0}, "window_s"),
                                           ({"window_s": math.nan}, "window_s"),
                                           ({"max_samples": 1}, "max_samples")])
def test_bad_arguments_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        ConstantVelocityEstimator(**kwargs)


def test_tracked_person_helpers_and_codes():
    p = TrackedPerson(id="p1", x=1.0, y=2.0, yaw=0.0, vx=3.0, vy=4.0)
    assert p.speed_mps == pytest.approx(5.0)
    assert p.predict_xy(0.5) == pytest.approx((2.5, 4.0))
    assert p.posture is Posture.STANDING and p.engagement is Engagement.UNKNOWN
    # codes of hri_msgs 0.9.0
    assert (Posture.SITTING, Engagement.ENGAGED, Engagement.DISENGAGING) == (2, 3, 4)
