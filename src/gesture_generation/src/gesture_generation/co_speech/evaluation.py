"""What the ablation measures on the test split, and the seed's Table 3.1 beside it.

- FGD (``fgd.FGD``) of the generated test clips against the real ones;
- joint MAE: mean distance (m, Yoon's bone lengths) between generated and real joints;
- acceleration difference: |mean acceleration of the generated joints - that of the real|
  (m/s^2, second differences at 15 fps), how much too still or too jittery the motion is.
Every clip is generated from its own 4 real seed poses, with the style's mean (no sampling).
"""

from __future__ import annotations

import numpy as np
import torch

from .model import Generator
from .skeleton import FPS, N_SEED, normalize_pose, to_positions
from .training import batch_tensors, run_generator

# the seed's Table 3.1 (FGD on TED): row name -> value
SEED_TABLE: dict[str, float] = {
    "yoon": 3.729,
    "trimodal_gru": 1.44,
    "audio_gru": 1.88,
    "text_gru": 3.52,
    "trimodal_transformer": 4.10,
    "audio_transformer": 5.04,
    "text_transformer": 7.32,
}
LABELS: dict[str, str] = {
    "yoon": "Yoon et al. (word TCN, GRU)",
    "trimodal_gru": "trimodal, GRU",
    "audio_gru": "audio only, GRU",
    "text_gru": "text only, GRU",
    "trimodal_transformer": "trimodal, Transformer",
    "audio_transformer": "audio only, Transformer",
    "text_transformer": "text only, Transformer",
    "random_clip": "random training clip",
}


@torch.no_grad()
def generate_split(gen: Generator, split, batch: int = 64) -> np.ndarray:
    """(N, 34, 27) generated clips for every sample of a split, unit bones."""
    gen.eval()
    out = [
        run_generator(
            gen, batch_tensors(split, np.arange(i, min(i + batch, len(split))))
        ).poses.numpy()
        for i in range(0, len(split), batch)
    ]
    return normalize_pose(np.concatenate(out))


def random_clips(train_poses: np.ndarray, n: int, seed: int = 0) -> np.ndarray:
    """The replay baseline: n random training clips."""
    return train_poses[np.random.default_rng(seed).integers(0, len(train_poses), n)]


def joint_mae(gen: np.ndarray, real: np.ndarray) -> float:
    """Mean joint distance (m) over the generated frames (after the seed)."""
    d = to_positions(gen[:, N_SEED:]) - to_positions(real[:, N_SEED:])
    return float(np.linalg.norm(d, axis=-1).mean())


def mean_acceleration(poses: np.ndarray) -> float:
    """Mean joint acceleration magnitude (m/s^2) of (N, T, 27) clips."""
    p = to_positions(poses)
    return float(np.linalg.norm(np.diff(p, n=2, axis=1) * FPS**2, axis=-1).mean())


def acceleration_difference(gen: np.ndarray, real: np.ndarray) -> float:
    return abs(mean_acceleration(gen) - mean_acceleration(real))


def markdown_table(rows: dict[str, dict[str, float]]) -> str:
    """The ablation table: ours (FGD, MAE, acc. diff.) beside the seed's FGD."""
    lines = [
        "| method | FGD (ours) | FGD (seed, TED) | joint MAE (m) | acc. diff. (m/s²) |",
        "|---|---|---|---|---|",
    ]
    for name, r in rows.items():
        seed = SEED_TABLE.get(name)
        lines.append(
            f"| {LABELS.get(name, name)} | {r['fgd']:.3f} | "
            f"{'' if seed is None else f'{seed:.3f}'} | {r['mae']:.4f} | {r['acc']:.3f} |"
        )
    return "\n".join(lines)


def evaluate(generators: dict, test, train_poses: np.ndarray, fgd) -> dict[str, dict[str, float]]:
    """FGD, MAE and acceleration difference of each generator, and of the replay baseline."""
    rows = {}
    for name, gen in generators.items():
        g = generate_split(gen, test)
        rows[name] = {
            "fgd": fgd(g),
            "mae": joint_mae(g, test.poses),
            "acc": acceleration_difference(g, test.poses),
        }
    r = random_clips(train_poses, len(test))
    rows["random_clip"] = {
        "fgd": fgd(r),
        "mae": joint_mae(r, test.poses),
        "acc": acceleration_difference(r, test.poses),
    }
    return rows
