"""Aiming the head and the arms at a target; the server's configuration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gesture_generation.library import LIBRARY_PATH
from gesture_generation.motions import load_motions_file, validate_motion
from gesture_generation.pointing import aim_chain, chain_joints, pointing_motion

from gesture_generation.config import GestureConfig


@pytest.mark.parametrize(
    "target", [(2.0, 0.0, 1.4), (1.0, -2.0, 1.2), (1.0, 2.0, 1.2), (2.0, 0.5, 0.8)]
)
def test_head_looks_at_reachable_targets(model, target) -> None:
    aim = aim_chain(model, "base_footprint", "sellion_link", np.array(target))
    assert aim.error_rad < 0.05
    pan = aim.positions["head_1_joint"]
    assert math.copysign(1, pan) == math.copysign(1, target[1]) or abs(target[1]) < 1e-9
    for name, value in aim.positions.items():
        assert model.joint(name).within(value)


def test_head_behind_is_clamped_to_the_limit(model) -> None:
    aim = aim_chain(model, "base_footprint", "sellion_link", np.array([-1.0, -0.5, 1.4]))
    assert aim.positions["head_1_joint"] == pytest.approx(model.joint("head_1_joint").lower)
    assert aim.error_rad > 0.5


@pytest.mark.parametrize(
    "side, target",
    [("right", (2.0, -1.0, 1.2)), ("left", (2.0, 1.0, 1.2)), ("right", (2.0, 0.0, 1.0))],
)
def test_arm_points_at_targets_within_limits(model, side, target) -> None:
    aim = aim_chain(
        model, "base_footprint", f"hand_{side}_link", np.array(target), "from_root_joint"
    )
    assert set(aim.positions) == set(chain_joints(model, "base_footprint", f"hand_{side}_link"))
    assert aim.error_rad < 0.3
    for name, value in aim.positions.items():
        assert model.joint(name).within(value)


def test_non_finite_target_is_refused(model) -> None:
    with pytest.raises(ValueError, match="target must be 3 finite coordinates"):
        aim_chain(model, "base_footprint", "sellion_link", np.array([np.nan, 0.0, 1.0]))


def test_pointing_motion_goes_holds_and_returns(model) -> None:
    base = load_motions_file(LIBRARY_PATH)["point_right"]
    pose = {"head_1_joint": -0.8, "head_2_joint": 0.1, "arm_right_1_joint": 0.9}
    motion = pointing_motion(base, pose, model, hold_s=1.5, speed_radps=0.8)
    validate_motion(motion, model)
    pan = motion.joints.index("head_1_joint")
    np.testing.assert_allclose(motion.positions[:, pan], [-0.8, -0.8, 0.0])
    assert motion.times[1] == 1.5
    # a joint the pose does not set keeps the base motion's held value
    j3 = motion.joints.index("arm_right_3_joint")
    assert motion.positions[0, j3] == pytest.approx(1.05)
    assert motion.final() == base.final()


def test_config_defaults_and_errors() -> None:
    cfg = GestureConfig.from_params({})
    assert cfg.busy_policy == "preempt"
    with pytest.raises(ValueError, match=r"busy_policy='wait': allowed values are"):
        GestureConfig.from_params({"busy_policy": "wait"})
    with pytest.raises(ValueError, match=r"rate_hz=0: must be a finite number > 0"):
        GestureConfig.from_params({"rate_hz": 0})
    with pytest.raises(ValueError, match=r"unknown parameters \['rate'\]"):
        GestureConfig.from_params({"rate": 10})
    with pytest.raises(ValueError, match=r"unknown parameters \['controllers'\]"):
        GestureConfig.from_params({"controllers": {}})  # the robot's: /robot/controllers
    with pytest.raises(ValueError, match=r"parameter pointing=.*must map names to non-empty"):
        GestureConfig.from_params({"pointing": {"point_right": ""}})
