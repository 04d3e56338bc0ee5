"""The robot model reads ARI's constants from the shipped description and configuration."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from spring_common.robot_model import (
    DEFAULT_CONTROLLERS,
    BaseLimits,
    Frames,
    RobotModel,
    RobotModelError,
    controllers_from_params,
)

BRINGUP = Path(__file__).resolve().parents[3] / "spring_bringup"


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel.from_urdf((BRINGUP / "urdf" / "ari.urdf").read_text())


def test_real_joint_names_and_limits(model):
    head_pan = model.joint("head_1_joint")
    assert math.degrees(head_pan.upper) == pytest.approx(75.0)
    assert math.degrees(head_pan.lower) == pytest.approx(-75.0)
    tilt = model.joint("head_2_joint")
    assert (math.degrees(tilt.lower), math.degrees(tilt.upper)) == pytest.approx((-15.0, 25.0))
    assert head_pan.max_velocity == pytest.approx(3.0)
    assert model.joints_of_group("arm_left_") == [f"arm_left_{i}_joint" for i in range(1, 6)]
    assert math.degrees(model.joint("arm_right_5_joint").upper) == pytest.approx(115.0)
    assert model.joint("arm_right_3_joint").max_velocity == pytest.approx(2.35)


def test_base_geometry_is_ari_v2(model):
    assert model.wheel_radius_m == pytest.approx(0.1)
    assert model.wheel_separation_m == pytest.approx(0.4668)
    assert 0.2 < model.base_radius_m < 0.35


def test_clamp_and_unknown_joint(model):
    assert model.joint("head_2_joint").clamp(1.0) == pytest.approx(math.radians(25))
    with pytest.raises(RobotModelError, match="unknown joint 'neck_joint'.*head_1_joint"):
        model.joint("neck_joint")


def test_forward_kinematics_pan_turns_the_camera(model):
    ahead = model.transform("base_footprint", "head_front_camera_link")[:3, 3]
    left = model.transform("base_footprint", "head_front_camera_link",
                           {"head_1_joint": math.pi / 2})
    assert ahead[0] > 0 and abs(ahead[1]) < 1e-9
    assert left[1, 3] > 0 and abs(left[0, 3]) < 1e-9
    # positive tilt looks down: the camera's x axis points below the horizon
    down = model.transform("base_footprint", "head_front_camera_link", {"head_2_joint": 0.3})
    assert down[2, 0] < 0
    assert np.allclose(down[:3, :3] @ down[:3, :3].T, np.eye(3))


def test_base_limits_from_shipped_yaml():
    base_yaml = (BRINGUP / "config/robot/base.yaml").read_text()
    limits = BaseLimits.from_params(yaml.safe_load(base_yaml))
    assert limits.max_linear_mps == 1.0 and limits.min_linear_mps == -0.2
    assert math.degrees(limits.max_angular_radps) == pytest.approx(120, abs=0.01)
    assert limits.clamp(3.0, -9.0) == (1.0, -limits.max_angular_radps)
    # 0.25 s without a command, then 1 s to stop from full speed (linear and angular alike)
    assert limits.stop_time_s == pytest.approx(1.25)
    slow_turns = dataclasses.replace(limits, max_angular_accel_radps2=limits.max_angular_radps / 2)
    assert slow_turns.stop_time_s == pytest.approx(2.25)  # the slower of the two decides


def test_bad_configuration_is_named():
    with pytest.raises(RobotModelError, match="lack 'max_velocity'"):
        BaseLimits.from_params({"linear": {"x": {}}})
    with pytest.raises(RobotModelError, match="unknown frame names \\['bse'\\]"):
        Frames.from_params({"bse": "base_link"})
    with pytest.raises(RobotModelError, match="not valid XML"):
        RobotModel.from_urdf("<robot")


def test_frames_from_shipped_yaml():
    frames = Frames.from_params(yaml.safe_load((BRINGUP / "config/robot/frames.yaml").read_text()))
    assert (frames.map, frames.odom, frames.base) == ("map", "odom", "base_footprint")


def test_controllers_from_shipped_yaml_are_the_defaults():
    """Nodes started without robot.launch use DEFAULT_CONTROLLERS: the same as the file."""
    shipped = yaml.safe_load((BRINGUP / "config/robot/controllers.yaml").read_text())
    assert controllers_from_params(shipped) == DEFAULT_CONTROLLERS
    assert controllers_from_params({}) == DEFAULT_CONTROLLERS
    model = RobotModel.from_urdf((BRINGUP / "urdf/ari.urdf").read_text())
    for name, controller in DEFAULT_CONTROLLERS.items():
        assert model.joints_of_group(controller.joints), name


@pytest.mark.parametrize(("params", "message"), [
    ({"head_controller": "head_"}, "'head_controller' must set exactly joints and part"),
    ({"head_controller": {"joints": "head_"}}, "must set exactly joints and part"),
    ({"head_controller": {"joints": "", "part": "head"}}, "joints '' must be a joint-name prefix"),
    ({"head_controller": {"joints": "head_", "part": "neck"}}, "part 'neck' is not a part"),
    (["head_controller"], "must map controller names"),
])
def test_bad_controllers_are_named(params, message):
    with pytest.raises(RobotModelError, match=message) as caught:
        controllers_from_params(params)
    assert "/robot/controllers" in str(caught.value)
