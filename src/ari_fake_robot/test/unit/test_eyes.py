"""Eyes: follow a point with a saturating speed, within the eye range."""

import math

import pytest
from ari_fake_robot.eyes import Eyes, EyesConfig

DT = 0.02


def test_eyes_converge_on_a_target_within_range():
    eyes = Eyes(EyesConfig())
    target = (2.0, 0.4, -0.2)
    for _ in range(100):
        eyes.step(DT, target)
    assert eyes.gaze_point() == pytest.approx(target, abs=1e-3)
    assert not eyes.saturated


def test_speed_saturates():
    cfg = EyesConfig(max_speed_radps=2.0, gain_per_s=50.0)
    eyes = Eyes(cfg)
    eyes.step(DT, (1.0, 1.0, 0.0))
    assert eyes.yaw == pytest.approx(cfg.max_speed_radps * DT)


def test_range_limits_the_gaze_and_reports_it():
    cfg = EyesConfig(max_yaw_rad=0.3, max_pitch_rad=0.2)
    eyes = Eyes(cfg)
    for _ in range(200):
        eyes.step(DT, (0.0, 3.0, 5.0))  # far left and high up
    assert eyes.yaw == pytest.approx(0.3) and eyes.pitch == pytest.approx(0.2)
    assert eyes.saturated
    assert math.dist((0, 0, 0), eyes.gaze_point()) == pytest.approx(math.hypot(3.0, 5.0))


def test_no_target_returns_to_rest():
    eyes = Eyes(EyesConfig(rest_distance_m=1.5))
    for _ in range(50):
        eyes.step(DT, (1.0, 0.3, 0.0))
    for _ in range(100):
        eyes.step(DT, None)
    assert eyes.gaze_point() == pytest.approx((1.5, 0.0, 0.0), abs=1e-3)


def test_config_validation():
    with pytest.raises(ValueError, match="max_speed_radps"):
        EyesConfig(max_speed_radps=0.0)
