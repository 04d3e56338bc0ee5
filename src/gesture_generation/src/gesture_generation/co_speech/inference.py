"""Gestures for an utterance of any length: windows of 34 frames every 30, each seeded by the
last 4 poses of the one before; on the 4 overlapping frames the previous window's poses and the
new window's raw output are blended linearly (Yoon's synthesis: weights (n - j) / (n + 1) and
(j + 1) / (n + 1)), so the seam follows the new window's own idea of those frames.
"""

from __future__ import annotations

import numpy as np
import torch

from .dataset import audio_window
from .model import Generator
from .skeleton import N_FRAMES, N_SEED, STRIDE


@torch.no_grad()
def generate_long(
    gen: Generator,
    audio: np.ndarray,
    text: np.ndarray,
    speaker: int,
    seed: np.ndarray,
    n_frames: int,
    words: np.ndarray | None = None,
) -> np.ndarray:
    """(n_frames, 27) poses for a whole utterance.

    audio: 16 kHz samples of the utterance; text: (384,) its sentence embedding; seed: (4, 27)
    the poses before it (the rest pose); words: (n_frames,) word ids per frame (TCN variant).
    """
    if n_frames < N_FRAMES:
        raise ValueError(f"n_frames must be >= {N_FRAMES}, got {n_frames}")
    gen.eval()
    n_win = int(np.ceil((n_frames - N_FRAMES) / STRIDE)) + 1
    words = (
        np.zeros(N_FRAMES + STRIDE * n_win, np.int64)
        if words is None
        else np.pad(words, (0, max(0, N_FRAMES + STRIDE * n_win - len(words))))
    )
    out = np.zeros((STRIDE * (n_win - 1) + N_FRAMES, seed.shape[-1]), np.float32)
    text_t = torch.as_tensor(text, dtype=torch.float32)[None]
    spk = torch.tensor([speaker])
    cur_seed = torch.as_tensor(seed, dtype=torch.float32)[None]
    for w in range(n_win):
        s = w * STRIDE
        res = gen(
            cur_seed,
            torch.from_numpy(audio_window(audio, s))[None],
            text_t,
            torch.from_numpy(words[s : s + N_FRAMES])[None],
            spk,
        )
        poses, raw = res.poses[0].numpy(), res.raw[0].numpy()
        if w > 0:
            j = np.arange(N_SEED)[:, None]
            poses[:N_SEED] = (out[s : s + N_SEED] * (N_SEED - j) + raw[:N_SEED] * (j + 1)) / (
                N_SEED + 1
            )
        out[s : s + N_FRAMES] = poses
        cur_seed = res.poses[:, -N_SEED:]
    return out[:n_frames]
