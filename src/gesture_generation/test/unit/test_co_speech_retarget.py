"""Retargeting Yoon's direction vectors to ARI's arm and head joints (URDF kinematics, limits)."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from gesture_generation.co_speech import motion as synth
from gesture_generation.co_speech.inference import generate_long
from gesture_generation.co_speech.model import Generator, ModelConfig
from gesture_generation.co_speech.retarget import RetargetConfig, Retargeter, yoon_to_base
from gesture_generation.co_speech.skeleton import (
    FPS,
    HEAD,
    L_FORE,
    L_UPPER,
    NECK,
    POSE_DIM,
    R_FORE,
    R_UPPER,
    SAMPLE_RATE,
)
from gesture_generation.motions import validate_motion
from spring_common.robot_model import RobotModel


@pytest.fixture(scope="module")
def retargeter(model) -> Retargeter:
    return Retargeter(model)


def key_poses(n: int, right: str, left: str = "rest") -> np.ndarray:
    """n frames: the first half at rest, the second with the right arm in ``right``."""
    p = np.zeros((n, POSE_DIM))
    for side, bones, key in ((-1, (R_UPPER, R_FORE), right), (1, (L_UPPER, L_FORE), left)):
        rest = synth.REST(side)
        stroke = rest if key == "rest" else synth.STROKES[key][0](side)
        for b, r, s in zip(bones, rest, stroke, strict=True):
            p[: n // 2, 3 * b : 3 * b + 3] = r
            p[n // 2 :, 3 * b : 3 * b + 3] = s
    p[:, 3 * NECK : 3 * NECK + 3] = synth._NECK
    p[:, 3 * HEAD : 3 * HEAD + 3] = synth._HEAD
    return p


def within_limits(model: RobotModel, traj, velocity_scale: float) -> None:
    dt = np.diff(traj.times_s)
    for k, name in enumerate(traj.joints):
        j = model.joint(name)
        q = traj.positions[:, k]
        assert np.all(q >= j.lower - 1e-9) and np.all(q <= j.upper + 1e-9), name
        speed = np.abs(np.diff(q)) / dt
        assert speed.max() <= velocity_scale * j.max_velocity + 1e-9, (name, speed.max())


def test_joints_come_from_the_robot_description(retargeter, model):
    assert retargeter.joints == tuple(
        [f"arm_right_{i}_joint" for i in range(1, 5)]
        + [f"arm_left_{i}_joint" for i in range(1, 5)]
        + ["head_1_joint", "head_2_joint"]
    )
    assert all(model.joint(n).movable for n in retargeter.joints)


def test_axes():
    np.testing.assert_allclose(yoon_to_base(np.array([1.0, 0, 0])), [0, 1, 0])  # speaker's left
    np.testing.assert_allclose(yoon_to_base(np.array([0, 1.0, 0])), [0, 0, -1])  # down
    np.testing.assert_allclose(yoon_to_base(np.array([0, 0, 1.0])), [1, 0, 0])  # forward


def test_directions_are_kept_where_ari_can_reach_them(retargeter):
    """A reach toward the listener ("you") is reproduced within ~0.3 of the unit vectors, and the
    rest pose closely; the side is kept (the left arm stays at rest)."""
    poses = key_poses(40, "you")
    traj = retargeter.retarget(poses)
    d = yoon_to_base(poses.reshape(40, 9, 3))
    right = retargeter.arms["right"]
    u, f = right.directions(traj.positions[:, :4])
    assert np.linalg.norm(u[0] - d[0, R_UPPER]) < 0.1 and np.linalg.norm(f[0] - d[0, R_FORE]) < 0.2
    assert np.linalg.norm(u[-1] - d[-1, R_UPPER]) < 0.3
    assert np.linalg.norm(f[-1] - d[-1, R_FORE]) < 0.35  # the elbow stops at its limit
    moved = np.abs(traj.positions[-1] - traj.positions[0])
    assert moved[:4].max() > 0.5 and moved[4:8].max() < 1e-6


def test_timing_is_kept(retargeter):
    """The stroke happens when the pose does (within the smoothing and the speed cap)."""
    traj = retargeter.retarget(key_poses(60, "you"))
    np.testing.assert_allclose(traj.times_s[1] - traj.times_s[0], 1 / FPS)
    q = traj.positions[:, 3]  # right elbow
    half = np.abs(q - q[0]) > 0.5 * abs(q[-1] - q[0])
    assert 28 <= int(np.argmax(half)) <= 38


def test_head_pan_follows_the_face(model):
    poses = key_poses(20, "rest")
    yaw = 0.3  # turn toward the speaker's left: Yoon's face direction rotated about y
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    for b in (NECK, HEAD):
        poses[10:, 3 * b : 3 * b + 3] = poses[10:, 3 * b : 3 * b + 3] @ rot.T
    traj = Retargeter(model, RetargetConfig(smooth_frames=0)).retarget(poses)
    pan = traj.positions[:, 8]
    assert abs(pan[0]) < 0.05 and pan[-1] == pytest.approx(yaw, abs=0.05)


@pytest.mark.parametrize("seed", [0, 1])
def test_random_generator_output_stays_within_limits(model, retargeter, seed):
    """An untrained generator's output (and plain noise) retargets within ARI's position and
    velocity limits, and the gesture server's validator accepts the motion."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    gen = Generator(ModelConfig(n_speakers=2, hidden=32, layers=1))
    n = 70
    seed_poses = rng.normal(size=(4, POSE_DIM)).astype(np.float32)
    audio = rng.normal(0, 0.1, int(n / FPS * SAMPLE_RATE)).astype(np.float32)
    text = rng.normal(size=384).astype(np.float32)
    for poses in (
        generate_long(gen, audio, text, 0, seed_poses, n),
        rng.normal(size=(n, POSE_DIM)),
    ):
        traj = retargeter.retarget(poses)
        within_limits(model, traj, retargeter.cfg.velocity_scale)
        validate_motion(traj.to_motion("co_speech"), model)


def test_bad_input_is_named(retargeter):
    with pytest.raises(ValueError, match="poses must be"):
        retargeter.retarget(np.zeros((10, 26)))
    bad = key_poses(10, "rest")
    bad[3, 5] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        retargeter.retarget(bad)
    with pytest.raises(ValueError, match="velocity_scale"):
        RetargetConfig(velocity_scale=1.5)


def test_the_motion_as_a_parameter(retargeter):
    traj = retargeter.retarget(key_poses(10, "big"))
    param = traj.to_param()
    assert param["joints"] == list(traj.joints) and len(param["points"]) == 10
    assert param["points"][0]["time_from_start"] == 0.0
