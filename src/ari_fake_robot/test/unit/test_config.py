"""FakeAriConfig: the shipped fake_ari.yaml loads; bad values are refused by name."""

from pathlib import Path

import pytest
import yaml

from ari_fake_robot.config import FakeAriConfig

CONFIG = Path(__file__).resolve().parents[2] / "config" / "fake_ari.yaml"


def shipped(**overrides):
    data = yaml.safe_load(CONFIG.read_text())
    data["world_file"] = "waiting_room.yaml"
    data.update(overrides)
    return data


def test_shipped_config_loads_with_its_defaults():
    cfg = FakeAriConfig.from_params(shipped(people={"sim": {}}))
    assert cfg.rate_hz == 50.0 and cfg.odom_noise_linear == 0.0
    assert cfg.local_grid.range_m == 5.0 and cfg.local_grid.unknown == -1
    assert cfg.eyes.max_yaw_rad == pytest.approx(0.35)
    assert cfg.hold_timeline is False


@pytest.mark.parametrize("overrides, message", [
    ({"rate": 50}, r"unknown parameter\(s\) \['rate'\]"),
    ({"rate_hz": 0}, "rate_hz: 0.0 must be a finite number > 0"),
    ({"rate_hz": "fast"}, "rate_hz: 'fast' must be a number"),
    ({"odom_noise_linear": -1}, "odom_noise_linear: -1.0 must be"),
    ({"seed": 1.5}, "seed: 1.5 must be an integer"),
    ({"hold_timeline": "yes"}, "hold_timeline: 'yes' must be true or false"),
    ({"local_grid": {"range": 3}}, r"local_grid: unknown parameter\(s\) \['range'\]"),
    ({"local_grid": {"p_free": 0.7}}, "p_free < 0.5 < p_occupied"),
    ({"local_grid": {"unknown": 3}}, "unknown=3 must be -1 or 50"),
    ({"eyes": {"max_speed_radps": "x"}}, "eyes.max_speed_radps: 'x' must be a number"),
    ({"controllers": {"head_controller": "head_"}}, r"unknown parameter\(s\) \['controllers'\]"),
    ({"initial_joints": {"arm_left_2_joint": "up"}}, "initial_joints.arm_left_2_joint"),
    ({"world_file": ""}, "world_file: '' must name a world file"),
])
def test_bad_values_are_named(overrides, message):
    with pytest.raises(ValueError, match=message):
        FakeAriConfig.from_params(shipped(**overrides))


def test_world_file_is_required():
    data = shipped()
    del data["world_file"]
    with pytest.raises(ValueError, match="world_file: missing"):
        FakeAriConfig.from_params(data)
