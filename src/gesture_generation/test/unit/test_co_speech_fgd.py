"""Fréchet Gesture Distance, its pose autoencoder, and the evaluation's metrics and table."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from gesture_generation.co_speech import evaluation
from gesture_generation.co_speech.fgd import (
    FGD,
    PoseAutoencoder,
    frechet_distance,
    gaussian,
    train_autoencoder,
)
from gesture_generation.co_speech.skeleton import N_FRAMES, POSE_DIM, normalize_pose


def clips(n: int, shift: float = 0.0, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(N_FRAMES)[None, :, None] / 15
    x = np.sin(2 * t + rng.uniform(0, 6, (n, 1, POSE_DIM))) * rng.uniform(0.2, 0.6, (n, 1, 1))
    return normalize_pose(x + shift + np.linspace(-1, 1, POSE_DIM)).astype(np.float32)


def test_closed_form_example():
    # means 3 apart in 1-D and variances 1 and 4: 3^2 + 1 + 4 - 2 * sqrt(4) = 10
    assert frechet_distance(
        np.zeros(1), np.eye(1), np.full(1, 3.0), 4 * np.eye(1)
    ) == pytest.approx(10.0)
    # 2-D, commuting covariances diag(1, 9) and diag(4, 1): 2 + (1 + 4 - 4) + (9 + 1 - 6) = 7
    d = frechet_distance(np.zeros(2), np.diag([1.0, 9.0]), np.ones(2), np.diag([4.0, 1.0]))
    assert d == pytest.approx(7.0)


def test_identical_gaussians_are_at_distance_zero():
    f = np.random.default_rng(0).normal(size=(200, 8))
    assert frechet_distance(*gaussian(f), *gaussian(f)) == pytest.approx(0.0, abs=1e-6)


@pytest.fixture(scope="module")
def fgd():
    torch.set_num_threads(1)
    real = clips(300)
    return FGD(train_autoencoder(real, steps=150, batch=32, seed=0), real), real


def test_fgd_is_zero_for_identical_sets_and_grows_with_a_shift(fgd):
    score, real = fgd
    assert score(real) == pytest.approx(0.0, abs=1e-5)
    shifted = [score(clips(300, shift=s, seed=1)) for s in (0.0, 0.2, 0.6)]
    assert shifted[0] < shifted[1] < shifted[2], shifted


def test_autoencoder_shapes():
    ae = PoseAutoencoder()
    x = torch.zeros(3, N_FRAMES, POSE_DIM)
    assert ae.encode(x).shape == (3, 32) and ae(x).shape == x.shape


def test_mae_acceleration_and_table():
    real = clips(10)
    assert evaluation.joint_mae(real, real) == 0.0
    assert evaluation.acceleration_difference(real, real) == 0.0
    still = np.repeat(real[:, :1], N_FRAMES, axis=1)
    assert evaluation.acceleration_difference(still, real) == pytest.approx(
        evaluation.mean_acceleration(real)
    )
    assert evaluation.random_clips(real, 4, seed=0).shape == (4, N_FRAMES, POSE_DIM)
    table = evaluation.markdown_table(
        {
            "trimodal_gru": {"fgd": 1.0, "mae": 0.1, "acc": 0.2},
            "random_clip": {"fgd": 2.0, "mae": 0.2, "acc": 0.0},
        }
    )
    lines = table.splitlines()
    assert lines[2] == "| trimodal, GRU | 1.000 | 1.440 | 0.1000 | 0.200 |"
    assert lines[3].startswith("| random training clip | 2.000 |  |")
