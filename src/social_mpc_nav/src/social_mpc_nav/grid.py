"""Grids in the ``map`` frame: obstacle cost ``F_obs``, bilinear sampling, fixed-size windows.

A `Grid` is a (H, W) float array with row 0 at ``origin_y`` and column 0 at ``origin_x`` (cell
centres at origin + (index + 0.5) * resolution), the convention of nav_msgs/OccupancyGrid and of
``spring_common.world.OccupancyGrid``.

``F_obs`` (the SPRING design): with ``d`` the distance from a cell to the nearest obstacle (an
exact Euclidean distance transform), ``F_obs = r - d`` inside the margin ``r`` and 0 outside, so
it is ``r`` inside obstacles. ``r`` is the base radius from the robot description plus an inflation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage


@dataclass(frozen=True)
class Grid:
    """A map-aligned raster (cell values in ``data``, (H, W), row 0 at ``origin_y``)."""

    data: np.ndarray
    origin_x: float
    origin_y: float
    resolution_m: float

    @property
    def shape(self) -> tuple[int, int]:
        return self.data.shape

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, y_min, x_max, y_max) of the covered area (m)."""
        h, w = self.data.shape
        return (self.origin_x, self.origin_y, self.origin_x + w * self.resolution_m,
                self.origin_y + h * self.resolution_m)

    def world_to_cell(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the cell holding (x, y); may lie outside the grid."""
        return (int(np.floor((y - self.origin_y) / self.resolution_m)),
                int(np.floor((x - self.origin_x) / self.resolution_m)))

    def cell_to_world(self, row: int, col: int) -> tuple[float, float]:
        return (self.origin_x + (col + 0.5) * self.resolution_m,
                self.origin_y + (row + 0.5) * self.resolution_m)

    def contains(self, x: float, y: float) -> bool:
        r, c = self.world_to_cell(x, y)
        return 0 <= r < self.data.shape[0] and 0 <= c < self.data.shape[1]

    def value(self, x: float, y: float, outside: float = 0.0) -> float:
        """Value of the cell holding (x, y) (nearest), ``outside`` beyond the grid."""
        r, c = self.world_to_cell(x, y)
        if 0 <= r < self.data.shape[0] and 0 <= c < self.data.shape[1]:
            return float(self.data[r, c])
        return outside


def occupied_mask(occupancy: np.ndarray, threshold: int = 50, unknown_occupied: bool = True
                  ) -> np.ndarray:
    """Boolean obstacle mask of an occupancy array (0..100, -1 unknown)."""
    occ = np.asarray(occupancy)
    mask = occ >= threshold
    if unknown_occupied:
        mask |= occ < 0
    return mask


def distance_to_obstacles(mask: np.ndarray, resolution_m: float) -> np.ndarray:
    """Exact Euclidean distance (m) from every cell to the nearest obstacle cell (0 on
    obstacles)."""
    if not mask.any():
        return np.full(mask.shape, np.inf)
    return ndimage.distance_transform_edt(~mask) * resolution_m


def obstacle_cost(mask: np.ndarray, resolution_m: float, margin_m: float) -> np.ndarray:
    """``F_obs``: ``margin - d`` within ``margin`` of an obstacle, 0 beyond, ``margin`` on it."""
    d = distance_to_obstacles(mask, resolution_m)
    return np.clip(margin_m - d, 0.0, margin_m)


def bilinear(xp, data, origin, resolution_m, x, y):
    """Bilinear interpolation of cell-centred ``data`` (H, W) at points (x, y); clamped at edges.

    ``origin`` = (origin_x, origin_y). Differentiable in (x, y) under jax.
    """
    h, w = data.shape
    fx = (x - origin[0]) / resolution_m - 0.5
    fy = (y - origin[1]) / resolution_m - 0.5
    fx = xp.clip(fx, 0.0, w - 1.001)
    fy = xp.clip(fy, 0.0, h - 1.001)
    x0 = xp.floor(fx)
    y0 = xp.floor(fy)
    ax, ay = fx - x0, fy - y0
    c0, r0 = x0.astype(np.int32), y0.astype(np.int32)
    v00 = data[r0, c0]
    v01 = data[r0, c0 + 1]
    v10 = data[r0 + 1, c0]
    v11 = data[r0 + 1, c0 + 1]
    return (v00 * (1 - ax) * (1 - ay) + v01 * ax * (1 - ay) + v10 * (1 - ax) * ay + v11 * ax * ay)


def window(grid: Grid, cx: float, cy: float, shape: tuple[int, int], fill: float) -> Grid:
    """A fixed-shape sub-grid centred near (cx, cy), aligned with ``grid``'s cells; ``fill``
    outside."""
    h, w = shape
    r_c, c_c = grid.world_to_cell(cx, cy)
    r0, c0 = r_c - h // 2, c_c - w // 2
    out = np.full(shape, fill, dtype=np.float32)
    gh, gw = grid.data.shape
    rs, re = max(r0, 0), min(r0 + h, gh)
    cs, ce = max(c0, 0), min(c0 + w, gw)
    if rs < re and cs < ce:
        out[rs - r0:re - r0, cs - c0:ce - c0] = grid.data[rs:re, cs:ce]
    return Grid(out, grid.origin_x + c0 * grid.resolution_m, grid.origin_y + r0 * grid.resolution_m,
                grid.resolution_m)


def resample(src: Grid, pose_xyyaw: tuple[float, float, float], like: Grid,
             fill: float) -> np.ndarray:
    """``src`` (in a frame whose pose in map is ``pose_xyyaw``) resampled onto ``like``'s cells.

    Nearest neighbour; cells of ``like`` outside ``src`` get ``fill``. Used to bring the
    robot-centric /slam/grid_map into a map-aligned window.
    """
    h, w = like.data.shape
    xs = like.origin_x + (np.arange(w) + 0.5) * like.resolution_m
    ys = like.origin_y + (np.arange(h) + 0.5) * like.resolution_m
    gx, gy = np.meshgrid(xs, ys)
    px, py, yaw = pose_xyyaw
    c, s = np.cos(yaw), np.sin(yaw)
    lx = c * (gx - px) + s * (gy - py)
    ly = -s * (gx - px) + c * (gy - py)
    col = np.floor((lx - src.origin_x) / src.resolution_m).astype(int)
    row = np.floor((ly - src.origin_y) / src.resolution_m).astype(int)
    inside = (row >= 0) & (row < src.data.shape[0]) & (col >= 0) & (col < src.data.shape[1])
    out = np.full((h, w), fill, dtype=float)
    out[inside] = src.data[row[inside], col[inside]]
    return out


def line_of_sight(free: np.ndarray, a: tuple[int, int], b: tuple[int, int]) -> bool:
    """Whether every cell on the segment between cells ``a`` and ``b`` (row, col) is free."""
    n = int(max(abs(b[0] - a[0]), abs(b[1] - a[1]))) * 2 + 1
    rows = np.rint(np.linspace(a[0], b[0], n)).astype(int)
    cols = np.rint(np.linspace(a[1], b[1], n)).astype(int)
    h, w = free.shape
    if rows.min() < 0 or cols.min() < 0 or rows.max() >= h or cols.max() >= w:
        return False
    return bool(free[rows, cols].all())
