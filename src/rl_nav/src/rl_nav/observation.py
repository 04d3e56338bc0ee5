"""The policy's observation, built the same way in training (`env.py`) and on the robot
(`local_controller.py`) from what both have: the static map, the robot's pose, the people and the
waypoint the global path gives.

``"grid"`` float32 (C, N, N), robot-centric (columns = x forward, rows = y left, the base at the
centre, ``size_m`` square at ``resolution_m``):

- 0: static obstacles, a crop of the map's obstacle mask (1 occupied, 0 free; off the map counts
  as occupied). The mask is max-pooled to the grid's cell size first, so a wall one map cell
  thick never falls between two samples. With ``observation.obstacles: range_sensor`` the env
  puts the simulated range sensor's local grid here instead (`env.py`).
- 1: people's discs (1 inside; at least the cell holding the centre);
- 2-3 (``velocity_channels``): their (vx, vy) in the robot frame / ``max_person_speed_mps``,
  clipped to [-1, 1], on their discs.

``"goal"`` float32 (distance_m clipped to ``max_goal_distance_m``, angle_rad in [-pi, pi]) of a
point in the robot frame: the global path's current waypoint (``observation.goal: waypoint``,
the point the social MPC steers to as well) or the final goal (``final``).

The left-right mirror image of an observation (`mirror_observation`, the DQN family's replay
augmentation): the world reflected across the robot's heading line (y -> -y in the robot frame)
is the grid's rows reversed (row i is y = -size/2 + (i + 0.5) resolution, symmetric about the
base), the lateral velocity channel 3 negated (vy -> -vy; vx, the obstacles and the discs keep
their values) and the goal angle negated; the distance stays.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import ndimage
from social_mpc_nav.grid import Grid
from spring_common.people import wrap_angle

from rl_nav.env_config import ObservationConfig


def lateral_channels(config: ObservationConfig) -> tuple[int, ...]:
    """The grid channels whose sign flips in the mirror image: the people's vy (channel 3)."""
    return (3,) if config.velocity_channels else ()


def mirror_grid(grid, negate: Sequence[int] = (3,)):
    """The mirror image of a (..., C, H, W) grid (numpy array or torch tensor; a new one):
    rows (y) reversed, channels ``negate`` negated."""
    if hasattr(grid, "flip"):  # torch
        out = grid.flip(-2)
    else:
        out = np.flip(grid, -2).copy()
    for c in negate:
        out[..., c, :, :] = -out[..., c, :, :]
    return out


def mirror_goal(goal):
    """The mirror image of (..., 2) (distance, angle) goals: the angle negated (a new array)."""
    out = goal.clone() if hasattr(goal, "clone") else np.array(goal, copy=True)
    out[..., 1] = -out[..., 1]
    return out


def mirror_observation(obs: dict, negate: Sequence[int] = (3,), grid_key: str = "grid",
                       goal_key: str = "goal") -> dict:
    """The mirror image of a dict observation (see the module docstring); other keys kept."""
    out = dict(obs)
    out[grid_key] = mirror_grid(obs[grid_key], negate)
    out[goal_key] = mirror_goal(obs[goal_key])
    return out


class ObservationBuilder:
    """Builds observations for one `ObservationConfig`; caches the pooled mask of the last map."""

    def __init__(self, config: ObservationConfig, person_radius_m: float) -> None:
        self.cfg = config
        self.cells = int(round(config.size_m / config.resolution_m))
        self.n_channels = 4 if config.velocity_channels else 2
        centres = -config.size_m / 2 + (np.arange(self.cells) + 0.5) * config.resolution_m
        self.cell_x, self.cell_y = np.meshgrid(centres, centres)  # base frame, [row, col]
        # a person never vanishes between cell centres
        self.reach_m = max(person_radius_m, config.resolution_m * math.sqrt(0.5))
        self._mask_key: Grid | None = None
        self._pooled: np.ndarray | None = None

    def build(self, pose: Sequence[float], static_mask: Grid | None,
              people: Sequence[Sequence[float]], goal_xy: Sequence[float],
              obstacles: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """``people``: (x, y, vx, vy) in the map frame; ``obstacles``: channel 0 given as it is
        (the range sensor's grid), else cropped from ``static_mask``."""
        x, y, yaw = (float(v) for v in pose)
        c, s = math.cos(yaw), math.sin(yaw)
        grid = np.zeros((self.n_channels, self.cells, self.cells), np.float32)
        grid[0] = obstacles if obstacles is not None else self.crop(static_mask, x, y, c, s)
        for px, py, vx, vy in people:
            bx, by = c * (px - x) + s * (py - y), -s * (px - x) + c * (py - y)
            if abs(bx) > self.cfg.size_m or abs(by) > self.cfg.size_m:
                continue
            disc = (self.cell_x - bx) ** 2 + (self.cell_y - by) ** 2 <= self.reach_m**2
            grid[1][disc] = 1.0
            if self.cfg.velocity_channels:
                vmax = self.cfg.max_person_speed_mps
                grid[2][disc] = np.clip((c * vx + s * vy) / vmax, -1, 1)
                grid[3][disc] = np.clip((-s * vx + c * vy) / vmax, -1, 1)
        return {"grid": grid, "goal": self.goal(x, y, yaw, goal_xy)}

    def goal(self, x: float, y: float, yaw: float, goal_xy: Sequence[float]) -> np.ndarray:
        gx, gy = float(goal_xy[0]), float(goal_xy[1])
        distance = min(math.hypot(gx - x, gy - y), self.cfg.max_goal_distance_m)
        angle = wrap_angle(math.atan2(gy - y, gx - x) - yaw)
        lim = np.float32(math.pi)
        return np.array([distance, np.clip(np.float32(angle), -lim, lim)], np.float32)

    def crop(self, mask: Grid, x: float, y: float, c: float, s: float) -> np.ndarray:
        """The pooled mask sampled at the grid's cell centres (nearest cell; outside = 1)."""
        pooled = self.pooled(mask)
        mx = x + c * self.cell_x - s * self.cell_y
        my = y + s * self.cell_x + c * self.cell_y
        rows = np.floor((my - mask.origin_y) / mask.resolution_m).astype(int)
        cols = np.floor((mx - mask.origin_x) / mask.resolution_m).astype(int)
        h, w = pooled.shape
        inside = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w)
        out = np.ones(rows.shape, np.float32)
        out[inside] = pooled[rows[inside], cols[inside]]
        return out

    def pooled(self, mask: Grid) -> np.ndarray:
        if mask is not self._mask_key:
            size = max(1, int(math.ceil(self.cfg.resolution_m / mask.resolution_m - 1e-9)))
            data = np.asarray(mask.data, bool)
            self._pooled = (ndimage.maximum_filter(data, size=size) if size > 1 else data
                            ).astype(np.float32)
            self._mask_key = mask
        return self._pooled
