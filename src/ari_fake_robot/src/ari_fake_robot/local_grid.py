"""The robot-centric local occupancy grid (``/slam/grid_map``), simulated (ROS-free, numba).

A range sensor at ``sensor_offset_x_m`` ahead of the base centre casts ``n`` rays over its field
of view (enough that neighbouring rays are at most one cell apart at full range). Along each ray
the first hit is found: static obstacles by sampling the world's occupancy grid every half cell,
people's discs analytically (ray-circle intersection). A cell of the local grid is then

- *seen free* (``p_free``) when it lies in the field of view, within range, before its ray's hit;
- *seen occupied* (``p_occupied``) when it is a wall/furniture cell or inside a person's disc and
  lies no farther than one cell beyond its ray's hit (the visible surface);
- *unknown* (``unknown``, -1 as in nav_msgs/OccupancyGrid) otherwise: behind obstacles, out of
  range or out of the field of view.

The grid is square, centred on the base, aligned with ``base_footprint`` (x forward, y left):
cell (row, col) centre at ``(-size/2 + (col + 0.5) res, -size/2 + (row + 0.5) res)`` in that frame.

The work is done by two numba kernels (`_cast_rays`, `_fill_grid`; compiled once per machine,
``cache=True``): each ray walks its samples only up to its first hit, each cell is visited once
and tests only the people whose disc can reach it. `LocalGridSensor.compute_reference` and
`ray_hits_reference` are the straightforward numpy version they are tested against cell for cell
(and the fallback for non-finite input).

Example::

    sensor = LocalGridSensor(LocalGridConfig(), world.occupancy())
    data = sensor.compute((x, y, yaw), people_xy, people_radii)   # (H, W) int8
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.ndimage import distance_transform_cdt
from spring_common.world import OccupancyGrid


@dataclass(frozen=True)
class LocalGridConfig:
    """Size, resolution (m), sensor range (m), field of view (rad), probabilities (0..1)."""

    size_m: float = 6.0
    resolution_m: float = 0.05
    range_m: float = 5.0
    fov_rad: float = 2.0 * math.pi
    sensor_offset_x_m: float = 0.0
    p_occupied: float = 0.95
    p_free: float = 0.05
    unknown: int = -1

    def __post_init__(self) -> None:
        for name in ("size_m", "resolution_m", "range_m", "fov_rad"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"local_grid.{name}={value!r} must be a finite number > 0")
        if self.fov_rad > 2 * math.pi + 1e-9:
            raise ValueError(f"local_grid.fov_rad={self.fov_rad!r} must be <= 2 pi")
        if not math.isfinite(self.sensor_offset_x_m):
            raise ValueError(f"local_grid.sensor_offset_x_m={self.sensor_offset_x_m!r}: finite")
        for name in ("p_occupied", "p_free"):
            value = getattr(self, name)
            if not (0.0 <= value <= 1.0):
                raise ValueError(f"local_grid.{name}={value!r} must be within [0, 1]")
        if not (self.p_free < 0.5 < self.p_occupied):
            raise ValueError(f"local_grid: need p_free < 0.5 < p_occupied, got "
                             f"{self.p_free}, {self.p_occupied}")
        if self.unknown not in (-1, 50):
            raise ValueError(f"local_grid.unknown={self.unknown!r} must be -1 or 50")

    @property
    def cells(self) -> int:
        return max(1, round(self.size_m / self.resolution_m))

    @property
    def origin(self) -> float:
        """Coordinate (m, both axes) of the grid's corner in the base frame."""
        return -0.5 * self.cells * self.resolution_m


class LocalGridSensor:
    """Computes the local grid from the robot pose, the static map and people's discs."""

    def __init__(self, config: LocalGridConfig, static: OccupancyGrid) -> None:
        self.config = config
        self.static = static
        cfg = config
        n = cfg.cells
        centres = cfg.origin + (np.arange(n) + 0.5) * cfg.resolution_m
        self._lx, self._ly = np.meshgrid(centres, centres)   # cell centres, base frame
        sx, sy = self._lx - cfg.sensor_offset_x_m, self._ly
        self._range = np.hypot(sx, sy)
        bearing = np.arctan2(sy, sx)
        full = cfg.fov_rad >= 2 * math.pi - 1e-9
        self.n_rays = max(8, math.ceil(cfg.fov_rad * cfg.range_m / cfg.resolution_m))
        if full:
            self._angles = np.arange(self.n_rays) * (2 * math.pi / self.n_rays)
            step = 2 * math.pi / self.n_rays
            self._ray_of_cell = np.round(np.mod(bearing, 2 * math.pi) / step).astype(int)
            self._ray_of_cell %= self.n_rays
            self._in_fov = np.ones_like(bearing, dtype=bool)
        else:
            self._angles = np.linspace(-cfg.fov_rad / 2, cfg.fov_rad / 2, self.n_rays)
            step = cfg.fov_rad / (self.n_rays - 1)
            self._ray_of_cell = np.clip(np.round((bearing + cfg.fov_rad / 2) / step), 0,
                                        self.n_rays - 1).astype(int)
            self._in_fov = np.abs(bearing) <= cfg.fov_rad / 2 + 1e-9
        self._in_fov &= self._range <= cfg.range_m
        sample_step = min(cfg.resolution_m, static.resolution_m) / 2.0
        self._samples = np.arange(sample_step / 2, cfg.range_m, sample_step)
        self._skip = _free_samples(static, sample_step)
        self._p_occ = round(100 * cfg.p_occupied)
        self._p_free = round(100 * cfg.p_free)

    def ray_hits(self, pose: Sequence[float], people_xy: np.ndarray, people_radii: np.ndarray
                 ) -> np.ndarray:
        """Distance (m) of the first hit along each ray (inf: nothing within range)."""
        xy, radii = _people(people_xy, people_radii)
        if not _finite(pose, xy, radii):
            return self.ray_hits_reference(pose, xy, radii)
        return self._ray_hits(pose, xy, radii)

    def _ray_hits(self, pose: Sequence[float], xy: np.ndarray, radii: np.ndarray) -> np.ndarray:
        x, y, yaw = (float(v) for v in pose)
        offset = self.config.sensor_offset_x_m
        ox = x + math.cos(yaw) * offset
        oy = y + math.sin(yaw) * offset
        angles = self._angles + yaw
        st = self.static
        return _cast_rays(ox, oy, np.cos(angles), np.sin(angles), self._samples, self._skip,
                          st.data, st.origin_x, st.origin_y, st.resolution_m, xy, radii,
                          self.config.range_m)

    def compute(self, pose: Sequence[float], people_xy: np.ndarray | None = None,
                people_radii: np.ndarray | None = None) -> np.ndarray:
        """The local grid as an (H, W) int8 array (p_free, p_occupied or unknown per cell)."""
        xy, radii = _people(people_xy, people_radii)
        if not _finite(pose, xy, radii):
            return self.compute_reference(pose, xy, radii)
        hits = self._ray_hits(pose, xy, radii)
        x, y, yaw = (float(v) for v in pose)
        cfg = self.config
        st = self.static
        return _fill_grid(x, y, math.cos(yaw), math.sin(yaw), self._lx, self._ly, self._range,
                          self._in_fov, self._ray_of_cell, hits, st.data, st.origin_x,
                          st.origin_y, st.resolution_m, xy, radii, 1.5 * cfg.resolution_m,
                          cfg.origin, cfg.resolution_m, self._p_free, self._p_occ, cfg.unknown)

    # -- the reference: straightforward numpy (what the kernels are tested against) ----------
    def ray_hits_reference(self, pose: Sequence[float], people_xy: np.ndarray,
                           people_radii: np.ndarray) -> np.ndarray:
        """`ray_hits` in plain numpy: every sample of every ray, every ray against every disc."""
        x, y, yaw = (float(v) for v in pose)
        ox = x + math.cos(yaw) * self.config.sensor_offset_x_m
        oy = y + math.sin(yaw) * self.config.sensor_offset_x_m
        angles = self._angles + yaw
        dx, dy = np.cos(angles), np.sin(angles)
        # static: sample every half cell, first occupied (or off-map) sample
        px = ox + dx[:, None] * self._samples[None, :]
        py = oy + dy[:, None] * self._samples[None, :]
        rows, cols = self.static.world_to_cell(px, py)
        inside = self.static.inside(rows, cols)
        occupied = ~inside
        occupied[inside] = self.static.data[rows[inside], cols[inside]] >= 50
        first = np.argmax(occupied, axis=1)
        hits = np.where(occupied.any(axis=1), self._samples[first], np.inf)
        # people: ray-circle intersection
        xy = np.asarray(people_xy, dtype=float).reshape(-1, 2)
        radii = np.asarray(people_radii, dtype=float).reshape(-1)
        if len(radii):
            cx, cy = xy[:, 0] - ox, xy[:, 1] - oy
            along = dx[:, None] * cx[None, :] + dy[:, None] * cy[None, :]     # (rays, people)
            perp2 = (cx * cx + cy * cy)[None, :] - along**2
            half = np.sqrt(np.maximum(radii[None, :] ** 2 - perp2, 0.0))
            t_hit = np.where(along - half > 0, along - half, 0.0)
            valid = (perp2 <= radii[None, :] ** 2) & (along + half > 0)
            hits = np.minimum(hits, np.where(valid, t_hit, np.inf).min(axis=1))
        return np.where(hits <= self.config.range_m, hits, np.inf)

    def compute_reference(self, pose: Sequence[float], people_xy: np.ndarray | None = None,
                          people_radii: np.ndarray | None = None) -> np.ndarray:
        """`compute` in plain numpy: every cell against the static map and every disc."""
        cfg = self.config
        xy = np.zeros((0, 2)) if people_xy is None else np.asarray(people_xy, float).reshape(-1, 2)
        radii = np.zeros(0) if people_radii is None else np.asarray(people_radii, float).ravel()
        hits = self.ray_hits_reference(pose, xy, radii)
        x, y, yaw = (float(v) for v in pose)
        c, s = math.cos(yaw), math.sin(yaw)
        gx = x + c * self._lx - s * self._ly
        gy = y + s * self._lx + c * self._ly
        rows, cols = self.static.world_to_cell(gx, gy)
        inside = self.static.inside(rows, cols)
        occupied = ~inside
        occupied[inside] = self.static.data[rows[inside], cols[inside]] >= 50
        for (px, py), r in zip(xy, radii, strict=True):
            occupied |= (gx - px) ** 2 + (gy - py) ** 2 <= r * r
        hit = hits[self._ray_of_cell]
        seen_free = self._in_fov & (self._range <= hit) & ~occupied
        seen_occupied = self._in_fov & (self._range <= hit + 1.5 * cfg.resolution_m) & occupied
        out = np.full(self._range.shape, cfg.unknown, dtype=np.int8)
        out[seen_free] = self._p_free
        out[seen_occupied] = self._p_occ
        return out


def _people(people_xy: np.ndarray | None, people_radii: np.ndarray | None
            ) -> tuple[np.ndarray, np.ndarray]:
    """People's centres as a contiguous (N, 2) float array and radii as (N,) (none: empty)."""
    xy = (np.zeros((0, 2)) if people_xy is None
          else np.ascontiguousarray(people_xy, dtype=float).reshape(-1, 2))
    radii = (np.zeros(0) if people_radii is None
             else np.ascontiguousarray(people_radii, dtype=float).reshape(-1))
    return xy, radii


def _finite(pose: Sequence[float], xy: np.ndarray, radii: np.ndarray) -> bool:
    return (all(math.isfinite(float(v)) for v in pose) and bool(np.isfinite(xy).all())
            and bool(np.isfinite(radii).all()))


def _free_samples(static: OccupancyGrid, sample_step: float) -> np.ndarray:
    """Per map cell, how many ray samples ahead are sure to fall on free cells: from a free
    cell whose nearest occupied or off-map cell is ``m`` cells away (chessboard distance), any
    point less than ``(m - 1)`` cells away (in x and in y, so along a ray too) lies on a free
    cell; 1e-6 of a cell is kept back for rounding. At least 1 (the next sample)."""
    occupied = np.pad(np.asarray(static.data) >= 50, 1, constant_values=True)
    m = distance_transform_cdt(~occupied, metric="chessboard")[1:-1, 1:-1]
    free_m = (np.maximum(m, 1) - 1 - 1e-6) * static.resolution_m
    return np.maximum(np.floor(free_m / sample_step), 1).astype(np.int64)


@njit(cache=True)
def _cast_rays(ox, oy, dx, dy, samples, skip, data, origin_x, origin_y, res, xy, radii,
               range_m):  # pragma: no cover - compiled (its Python body is not what runs)
    """`ray_hits_reference`'s arithmetic, operation for operation, each ray stopping at its
    first occupied (or off-map) sample and skipping the samples `_free_samples` proves free."""
    n_rays = dx.shape[0]
    n_samples = samples.shape[0]
    height, width = data.shape
    hits = np.empty(n_rays)
    for i in range(n_rays):
        hit = np.inf
        k = 0
        while k < n_samples:
            t = samples[k]
            col = np.floor((ox + dx[i] * t - origin_x) / res)
            row = np.floor((oy + dy[i] * t - origin_y) / res)
            if not (0 <= row < height and 0 <= col < width):
                hit = t
                break
            if data[int(row), int(col)] >= 50:
                hit = t
                break
            k += skip[int(row), int(col)]
        for j in range(radii.shape[0]):
            cx = xy[j, 0] - ox
            cy = xy[j, 1] - oy
            along = dx[i] * cx + dy[i] * cy
            perp2 = (cx * cx + cy * cy) - along * along
            r2 = radii[j] * radii[j]
            half = np.sqrt(max(r2 - perp2, 0.0))
            if perp2 <= r2 and along + half > 0:
                t_hit = along - half if along - half > 0 else 0.0
                hit = min(hit, t_hit)
        hits[i] = hit if hit <= range_m else np.inf
    return hits


@njit(cache=True)
def _fill_grid(x, y, c, s, lx, ly, rng, in_fov, ray_of_cell, hits, data, origin_x, origin_y,
               res, xy, radii, margin, grid_origin, grid_res, p_free, p_occ, unknown
               ):  # pragma: no cover - compiled
    """`compute_reference`'s cells, operation for operation: a person's disc is tested only on
    the cells of its bounding box (in the base frame, widened by one cell), the static map only
    where the cell is in view and no farther than its ray's hit plus the margin."""
    n_rows, n_cols = lx.shape
    height, width = data.shape
    person = np.zeros((n_rows, n_cols), dtype=np.bool_)
    for j in range(radii.shape[0]):
        px, py, rad = xy[j, 0], xy[j, 1], radii[j]
        # the disc's centre in the base frame; its box in cells, one cell wider on each side
        bx = c * (px - x) + s * (py - y)
        by = -s * (px - x) + c * (py - y)
        k0 = int(max(np.floor((bx - rad - grid_origin) / grid_res) - 1.0, 0.0))
        k1 = int(min(np.floor((bx + rad - grid_origin) / grid_res) + 2.0, float(n_cols)))
        r0 = int(max(np.floor((by - rad - grid_origin) / grid_res) - 1.0, 0.0))
        r1 = int(min(np.floor((by + rad - grid_origin) / grid_res) + 2.0, float(n_rows)))
        for r in range(r0, r1):
            for k in range(k0, k1):
                gx = x + c * lx[r, k] - s * ly[r, k]
                gy = y + s * lx[r, k] + c * ly[r, k]
                if (gx - px) * (gx - px) + (gy - py) * (gy - py) <= rad * rad:
                    person[r, k] = True
    out = np.empty((n_rows, n_cols), dtype=np.int8)
    for r in range(n_rows):
        for k in range(n_cols):
            out[r, k] = unknown
            hit = hits[ray_of_cell[r, k]]
            if not in_fov[r, k] or not rng[r, k] <= hit + margin:
                continue  # unknown, whatever the cell holds
            occupied = person[r, k]
            if not occupied:
                gx = x + c * lx[r, k] - s * ly[r, k]
                gy = y + s * lx[r, k] + c * ly[r, k]
                col = np.floor((gx - origin_x) / res)
                row = np.floor((gy - origin_y) / res)
                occupied = (not (0 <= row < height and 0 <= col < width)
                            or data[int(row), int(col)] >= 50)
            if occupied:
                out[r, k] = p_occ
            elif rng[r, k] <= hit:
                out[r, k] = p_free
    return out
