"""Yoon et al.'s 10-joint upper-body skeleton and the sample geometry shared by every module.

A pose is 9 unit direction vectors (27 values), one per bone, as in Yoon's ``dir_vec_pairs``;
joint positions follow from the bone lengths, spine at the origin. Axes: x to the image's right
(the speaker's left), y down, z toward the listener. Joints: 0 spine, 1 neck, 2 nose, 3 head top,
4-6 right shoulder, elbow, wrist, 7-9 left shoulder, elbow, wrist.
"""

from __future__ import annotations

import numpy as np

FPS = 15
N_FRAMES = 34  # frames in a sample
N_SEED = 4  # the first N_SEED frames are seed poses
STRIDE = 30  # frames between sample starts in a long utterance
SAMPLE_RATE = 16_000  # Hz
AUDIO_SAMPLES = 36_266  # int(N_FRAMES / FPS * SAMPLE_RATE): the audio of one sample
N_BONES = 9
POSE_DIM = 3 * N_BONES

# (parent joint, child joint, length): Yoon's dir_vec_pairs.
BONES: tuple[tuple[int, int, float], ...] = (
    (0, 1, 0.26),
    (1, 2, 0.18),
    (2, 3, 0.14),
    (1, 4, 0.22),
    (4, 5, 0.36),
    (5, 6, 0.33),
    (1, 7, 0.22),
    (7, 8, 0.36),
    (8, 9, 0.33),
)
N_JOINTS = 10
# bone index of each named segment
SPINE, NECK, HEAD, R_CLAVICLE, R_UPPER, R_FORE, L_CLAVICLE, L_UPPER, L_FORE = range(N_BONES)


def unit(v: np.ndarray) -> np.ndarray:
    """Normalise along the last axis (zero vectors stay zero)."""
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.maximum(n, 1e-9)


def normalize_pose(poses: np.ndarray) -> np.ndarray:
    """Make every bone of (..., 27) poses a unit vector again (after blending or noise)."""
    shape = poses.shape
    return unit(poses.reshape(*shape[:-1], N_BONES, 3)).reshape(shape)


def to_positions(poses: np.ndarray) -> np.ndarray:
    """(..., 27) direction vectors -> (..., 10, 3) joint positions (spine at the origin, m)."""
    d = poses.reshape(*poses.shape[:-1], N_BONES, 3)
    pos = np.zeros((*poses.shape[:-1], N_JOINTS, 3), dtype=poses.dtype)
    for b, (parent, child, length) in enumerate(BONES):
        pos[..., child, :] = pos[..., parent, :] + length * d[..., b, :]
    return pos


def from_positions(positions: np.ndarray) -> np.ndarray:
    """(..., 10, 3) joint positions -> (..., 27) unit direction vectors (Yoon's conversion)."""
    vecs = [positions[..., c, :] - positions[..., p, :] for p, c, _ in BONES]
    d = unit(np.stack(vecs, axis=-2))
    return d.reshape(*positions.shape[:-2], POSE_DIM)
