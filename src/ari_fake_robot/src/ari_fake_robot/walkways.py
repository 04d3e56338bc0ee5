"""A walker's way round walls and furniture (ROS-free).

The social force steers straight at the walker's goal. A walker whose goal lies behind a wall
pushes against it for ever: in campaign episode 20165, a walker bound for the other room stopped
in the doorway and closed it to the robot. `Walkways.via(a, b)` gives the points to pass on the
way from ``a`` to ``b``:

- none when the straight way keeps ``clearance_m`` (the person's radius) from every obstacle;
- else the corners of the fastest way round: fast marching (`skfmm.travel_time`) from ``b``, at
  a speed that falls near obstacles (within ``margin_m`` of the clearance), so that the way keeps
  to the middle of a doorway; then, walking down the arrival times from ``a``, the way's throats
  (its narrowest point nearby: a doorway's middle, the closest pass by a corner) and, where a
  throat is not in straight sight of the last corner, the last point that is;
- none either when ``a`` or ``b`` is not free or no way joins them (the walker goes straight, as
  before).

Ways are worked out when a walker heads for a new point, or stands still with the way ahead
blocked, not per step; the arrival times are kept per goal (a loop's points, a world's resets).

Example::

    ways = Walkways(ObstacleField.from_world(world, 0.05), clearance_m=0.25)
    ways.via((3.0, -2.0), (-2.5, 1.0))   # [array([-0.3, 1.6])]: through the doorway
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import skfmm

RAMP = 4  # full walking speed from RAMP x margin_m beyond the clearance: a room's middle
NEIGHBOURS = [(dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0)]


class Walkways:
    """Ways round the obstacles of one distance field (`people_sim.ObstacleField`)."""

    def __init__(self, field, clearance_m: float, margin_m: float = 0.2) -> None:
        self.field, self.clearance, self.margin = field, clearance_m, margin_m
        self.free = field.dist > clearance_m
        self._times: dict[tuple[int, int], np.ndarray] = {}  # arrival times per goal cell

    def via(self, a: Sequence[float], b: Sequence[float]) -> list[np.ndarray]:
        """The points to pass between ``a`` and ``b`` (both excluded); see the module."""
        a, b = np.asarray(a[:2], float), np.asarray(b[:2], float)
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
            return []
        return [] if self.clear(a, b, self.clearance) else self._round(a, b)

    def clear(self, a: np.ndarray, b: np.ndarray, clearance_m: float) -> bool:
        """Whether the segment keeps more than ``clearance_m`` from every obstacle."""
        n = max(2, int(math.ceil(np.linalg.norm(b - a) / (0.5 * self.field.res))) + 1)
        points = a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)
        d, _ = self.field.query(points)
        return bool(np.all(d > clearance_m))

    def _cell(self, xy: np.ndarray) -> tuple[int, int]:
        """(row, col) of ``xy``, clipped to the field."""
        rows, cols = self.field.cells(xy)
        return int(rows[0]), int(cols[0])

    def _centre(self, cell: tuple[int, int]) -> np.ndarray:
        return self.field.origin + (np.array([cell[1], cell[0]]) + 0.5) * self.field.res

    def _round(self, a: np.ndarray, b: np.ndarray) -> list[np.ndarray]:
        start, goal = self._cell(a), self._cell(b)
        if not (self.free[start] and self.free[goal]):
            return []
        if goal not in self._times:
            self._times[goal] = self._arrival_times(goal)
        cells = self._descend(self._times[goal], start, goal)
        if cells is None:
            return []
        points = [self._centre(c) for c in cells[1:-1]] + [b]
        room = [float(self.field.dist[c]) for c in cells[1:-1]] + [math.inf]
        corners, here, done = [], a, -1
        for k in [*self._throats(room), len(points) - 1]:
            while not self.clear(here, points[k], self.clearance):  # round a bend first
                j = done + 1
                while j + 1 < k and self.clear(here, points[j + 1], self.clearance):
                    j += 1
                corners.append(points[j])
                here, done = points[j], j
            if k < len(points) - 1:
                corners.append(points[k])
                here, done = points[k], k
        return corners

    def _throats(self, room: list[float]) -> list[int]:
        """Where the way is narrowest nearby (a doorway's middle, the closest pass by a corner):
        the least room within ``RAMP x margin_m`` either side, with more room at both ends of
        that stretch (not along a wall), and less than that much beyond the clearance."""
        res, narrow = self.field.res, self.clearance + RAMP * self.margin
        reach = max(1, int(round(RAMP * self.margin / res)))
        out = []
        for k, r in enumerate(room[:-1]):
            lo, hi = max(0, k - reach), min(len(room) - 1, k + reach)
            if (r < narrow and r == min(room[lo:hi + 1]) and r < room[lo] - res
                    and r < room[hi] - res and (not out or k - out[-1] > reach)):
                out.append(k)
        return out

    def _arrival_times(self, goal: tuple[int, int]) -> np.ndarray:
        """Travel times (s at 1 m/s in the open) to ``goal`` from every free cell (inf: none)."""
        f = self.field
        rows, cols = np.indices(f.dist.shape)
        phi = np.hypot(rows - goal[0], cols - goal[1]) * f.res - 0.5 * f.res
        speed = np.clip((f.dist - self.clearance) / (RAMP * self.margin), 0.05, 1.0)
        times = skfmm.travel_time(np.ma.MaskedArray(phi, ~self.free), speed, dx=f.res)
        return np.ma.filled(times.astype(float), np.inf)

    @staticmethod
    def _descend(times: np.ndarray, start: tuple[int, int], goal: tuple[int, int]
                 ) -> list[tuple[int, int]] | None:
        """The cells from ``start`` to ``goal`` down the arrival times; None if cut off."""
        if not math.isfinite(times[start]):
            return None
        h, w = times.shape
        cells = [start]
        while cells[-1] != goal:
            r, c = cells[-1]
            best = min(((r + dr, c + dc) for dr, dc in NEIGHBOURS
                        if 0 <= r + dr < h and 0 <= c + dc < w), key=lambda n: times[n])
            if times[best] >= times[r, c]:
                break  # the goal's own cell or a flat spot: close enough to go straight
            cells.append(best)
        return cells
