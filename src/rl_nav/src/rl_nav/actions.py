"""The agents' actions as base velocities (v m/s, w rad/s).

Discrete agents (DQN, DDQN, D3QN, A2C here) pick one of the seed's 28 (v, w) pairs; continuous
ones (DDPG, TD3, SAC) output a point of [-1, 1]^2 that is scaled to the base's limits. Those limits
are arguments: they come from the robot description (``spring_common.robot_model.BaseLimits``),
never from constants here.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from spring_common.robot_model import BaseLimits

LINEAR_SPEEDS_MPS: tuple[float, ...] = (0.0, 0.1, 0.2, 0.4)
ANGULAR_SPEEDS_RADPS: tuple[float, ...] = (-0.4, -0.2, -0.1, 0.0, 0.1, 0.2, 0.4)
N_DISCRETE_ACTIONS = len(LINEAR_SPEEDS_MPS) * len(ANGULAR_SPEEDS_RADPS)  # 28


def discrete_actions() -> np.ndarray:
    """The (28, 2) table of (v, w): index = i_v * 7 + i_w (v outer, w inner, both ascending)."""
    return np.array(
        [(v, w) for v in LINEAR_SPEEDS_MPS for w in ANGULAR_SPEEDS_RADPS], dtype=np.float64
    )


def mirrored_actions() -> np.ndarray:
    """(28,) int64: ``mirrored_actions()[i]`` is the action with the same v and the opposite w
    (the left-right mirror image of action i; 7 i_v + i_w -> 7 i_v + (6 - i_w), since the w
    table is symmetric). An involution: mirroring twice gives i back."""
    table = discrete_actions()
    out = np.empty(len(table), np.int64)
    for i, (v, w) in enumerate(table):
        (match,) = np.flatnonzero((table[:, 0] == v) & (table[:, 1] == -w))
        out[i] = match
    return out


def discrete_to_velocity(index: int) -> tuple[float, float]:
    """The (v, w) of discrete action ``index`` (what ``model.predict`` returns for a Discrete)."""
    index = int(index)
    if not 0 <= index < N_DISCRETE_ACTIONS:
        raise ValueError(f"discrete action {index} outside [0, {N_DISCRETE_ACTIONS})")
    n_w = len(ANGULAR_SPEEDS_RADPS)
    return LINEAR_SPEEDS_MPS[index // n_w], ANGULAR_SPEEDS_RADPS[index % n_w]


def continuous_to_velocity(
    action: np.ndarray | tuple[float, float], v_min: float, v_max: float, w_max: float
) -> tuple[float, float]:
    """A continuous action in [-1, 1]^2 -> (v, w) with v in [v_min, v_max], w in [-w_max, w_max].

    ``a[0]`` maps affinely onto [v_min, v_max] (-1 -> v_min, 1 -> v_max), ``a[1]`` onto
    [-w_max, w_max]. Components outside [-1, 1] (a Gaussian policy's sample, SB3's A2C/PPO in a
    Box) are clipped first, so the result never leaves the limits; a non-finite action is an error
    rather than a command.
    """
    a = np.asarray(action, dtype=np.float64).reshape(-1)
    if a.shape != (2,):
        raise ValueError(f"a continuous action is (a_v, a_w), got shape {np.shape(action)}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"non-finite action {a}")
    if not (math.isfinite(v_min) and math.isfinite(v_max) and math.isfinite(w_max)):
        raise ValueError(f"non-finite limits v in [{v_min}, {v_max}], |w| <= {w_max}")
    if v_min > v_max or w_max < 0:
        raise ValueError(f"need v_min <= v_max and w_max >= 0, got {v_min}, {v_max}, {w_max}")
    a_v, a_w = np.clip(a, -1.0, 1.0)
    v = v_min + 0.5 * (a_v + 1.0) * (v_max - v_min)
    w = a_w * w_max
    return float(min(max(v, v_min), v_max)), float(min(max(w, -w_max), w_max))


def to_velocity(action: Any, kind: str, limits: BaseLimits, allow_reverse: bool = False
                ) -> tuple[float, float]:
    """An agent's action as (v, w): ``kind`` "discrete" (an index of the 28 pairs) or
    "continuous" ([-1, 1]^2 within ``limits``; v from ``min_linear_mps`` if ``allow_reverse``,
    else from 0)."""
    if kind == "discrete":
        return discrete_to_velocity(int(np.asarray(action).reshape(-1)[0]))
    v_min = limits.min_linear_mps if allow_reverse else 0.0
    return continuous_to_velocity(action, v_min, limits.max_linear_mps, limits.max_angular_radps)
