"""The forward model shared by the MPC, the benchmark's simulator and the tests: a unicycle.

    x' = x + dt v cos(theta),  y' = y + dt v sin(theta),  theta' = theta + dt omega

with controls ``u = (v, omega)`` (m/s, rad/s), REP-103 axes (x forward, y left, theta
counter-clockwise from x). The MPC rolls it out from the robot's own frame at t = 0, i.e. from
(0, 0, 0), and maps the points to ``map`` with the robot's pose. The SPRING text writes the same
model with the robot's forward axis along y (``x' = x - dt v sin(theta)``, ``y' = y + dt v
cos(theta)``): its (x, y, theta) is our (-y, x, theta), i.e. our frame rotated by -90 degrees.
"""

from __future__ import annotations

import numpy as np


def step(state: np.ndarray, u: np.ndarray, dt_s: float) -> np.ndarray:
    """One step of the unicycle (numpy). ``state`` (3,) = (x, y, theta), ``u`` (2,) = (v, omega)."""
    x, y, th = state
    v, w = u
    return np.array([x + dt_s * v * np.cos(th), y + dt_s * v * np.sin(th), th + dt_s * w])


def rollout(xp, pose, u, dt_s: float):
    """States after each control: ``pose`` (3,), ``u`` (N, 2) -> (N, 3). Works with numpy and jax.

    Explicit Euler as in the model above: heading of step k is theta_{k-1}.
    """
    th = pose[2] + dt_s * xp.cumsum(u[:, 1])
    th_prev = xp.concatenate([pose[2:3], th[:-1]])
    x = pose[0] + dt_s * xp.cumsum(u[:, 0] * xp.cos(th_prev))
    y = pose[1] + dt_s * xp.cumsum(u[:, 0] * xp.sin(th_prev))
    return xp.stack([x, y, th], axis=-1)
