"""Global path: fast-marching travel time to the goal, steepest descent, line-of-sight waypoints.

The static obstacles are inflated by the robot's radius; cells within ``radius`` of an obstacle
cannot be crossed (except near the start, so that a robot parked close to a wall can leave).
The speed field slows down near obstacles (``1 / (1 + cost_slowdown * proximity)``), so that the
path keeps clear of walls, and, given a social layer (F_soc of the people standing still and of
the groups, on the planner's grid: `planning_grid`), in people's spaces
(``1 / (1 + people_slowdown * F_soc)``), so that it goes around someone standing in the way
where a way around exists, and through their space only where none does (the robot then waits
there, as it must). ``skfmm.travel_time`` gives the arrival time from the goal to every
cell; the path from the robot follows its steepest descent; it is then cut into waypoints, each
in line of sight of the previous one (the first of the robot) and at most ``waypoint_max_m`` apart.
A line of sight keeps ``sight_radius_m`` (the MPC's obstacle margin) from obstacles, and crosses
no cell whose F_soc reaches ``people_sight_level``: a shortcut grazing a door jamb or cutting
through someone's space would lead the MPC into a place it refuses to go.

Example:
    >>> import numpy as np
    >>> from social_mpc_nav.grid import Grid
    >>> occ = np.zeros((40, 40), bool); occ[:, 20] = True; occ[35:, 20] = False
    >>> planner = GlobalPlanner(PlannerParams(), robot_radius_m=0.2)
    >>> path = planner.plan(Grid(occ, 0.0, 0.0, 0.1), (0.5, 0.5), (3.5, 0.5))
    >>> bool(max(p[1] for p in path.points) > 3.4)   # it goes through the gap at the top
    True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import skfmm

from social_mpc_nav.config import PlannerParams
from social_mpc_nav.grid import Grid, distance_to_obstacles, line_of_sight


class PlanningError(Exception):
    """No path: ``kind`` is ``invalid`` (goal in or next to an obstacle, off the map) or
    ``unreachable`` (no free way from the robot to the goal)."""

    def __init__(self, kind: str, message: str):
        super().__init__(message)
        self.kind = kind


@dataclass(frozen=True)
class Path:
    points: np.ndarray  # (K, 2) map coordinates from the robot to the goal
    waypoints: np.ndarray  # (M, 2) line-of-sight waypoints, the last one the goal
    length_m: float
    sight: np.ndarray | None = None  # the planning grid's cells a line of sight may cross


class GlobalPlanner:
    """Fast-marching planner on a static obstacle mask (True = occupied)."""

    def __init__(self, params: PlannerParams, robot_radius_m: float,
                 sight_radius_m: float | None = None):
        self.params = params
        self.radius = robot_radius_m
        self.sight_radius = robot_radius_m if sight_radius_m is None else sight_radius_m
        self._key = None
        self._cache: tuple[Grid, np.ndarray, np.ndarray] | None = None

    def _prepare(self, mask: Grid) -> tuple[Grid, np.ndarray, np.ndarray]:
        """Coarse mask at the planner's resolution and distances to obstacles (cached per map)."""
        if self._key is mask and self._cache is not None:
            return self._cache
        k = max(1, int(round(self.params.resolution_m / mask.resolution_m)))
        h, w = mask.data.shape
        hh, ww = -(-h // k), -(-w // k)
        padded = np.ones((hh * k, ww * k), bool)  # beyond the map: occupied
        padded[:h, :w] = mask.data.astype(bool)
        coarse = padded.reshape(hh, k, ww, k).any(axis=(1, 3))
        grid = Grid(coarse, mask.origin_x, mask.origin_y, mask.resolution_m * k)
        dist = distance_to_obstacles(coarse, grid.resolution_m)
        self._key, self._cache = mask, (grid, coarse, dist)
        return self._cache

    def planning_grid(self, mask: Grid) -> Grid:
        """The grid the planner works on (``mask`` at ``resolution_m``): a social layer given to
        `plan` has its shape and cells."""
        return self._prepare(mask)[0]

    def check_goal(self, mask: Grid, goal_xy: tuple[float, float]) -> None:
        """Raise `PlanningError` (``invalid``) if the goal is off the map, in or too near an
        obstacle."""
        grid, coarse, dist = self._prepare(mask)
        r, c = grid.world_to_cell(*goal_xy)
        where = f"goal ({goal_xy[0]:.2f}, {goal_xy[1]:.2f})"
        if not (0 <= r < coarse.shape[0] and 0 <= c < coarse.shape[1]):
            raise PlanningError("invalid", f"{where} is off the map")
        if coarse[r, c] or mask.value(*goal_xy, outside=1.0):
            raise PlanningError("invalid", f"{where} is inside an obstacle")
        if dist[r, c] < self.radius:
            raise PlanningError(
                "invalid", f"{where} is {dist[r, c]:.2f} m from an "
                f"obstacle, closer than the robot's radius {self.radius:.2f} m")

    def plan(self, mask: Grid, start_xy: tuple[float, float], goal_xy: tuple[float, float],
             social: np.ndarray | None = None, keep_out: np.ndarray | None = None) -> Path:
        """The path from ``start_xy`` to ``goal_xy`` on ``mask`` (a boolean obstacle grid);
        ``social``: F_soc on `planning_grid` (none: the static map alone); ``keep_out``: cells
        of `planning_grid` that count as obstacles for the path (not for the goal's check); the
        path then keeps ``sight_radius_m`` from every obstacle, not only the robot's radius."""
        self.check_goal(mask, goal_xy)
        grid, coarse, dist = self._prepare(mask)
        if keep_out is not None:
            if keep_out.shape != coarse.shape:
                raise ValueError(f"keep-out cells of shape {keep_out.shape}, the planning "
                                 f"grid's is {coarse.shape}")
            coarse = coarse | keep_out
            dist = distance_to_obstacles(coarse, grid.resolution_m)
        res = grid.resolution_m
        h, w = coarse.shape
        sr, sc = grid.world_to_cell(*start_xy)
        if not (0 <= sr < h and 0 <= sc < w):
            raise PlanningError("unreachable", "the robot is off the map")
        gr, gc = grid.world_to_cell(*goal_xy)
        rows, cols = np.mgrid[0:h, 0:w]
        near_start = (rows - sr) ** 2 + (cols - sc) ** 2 <= (2.0 * self.radius / res + 1.5) ** 2
        # around kept-out spaces only by ways as wide as the MPC keeps from walls: a squeeze
        # between a wall and someone's space is left to the plan without them (the caller's)
        clear = self.radius if keep_out is None else self.sight_radius
        passable = (dist >= clear) | (near_start & ~coarse)
        proximity = np.clip(1.0 - (dist - self.radius) / max(self.radius, res), 0.0, 1.0)
        slowdown = self.params.cost_slowdown * proximity
        sight = dist >= self.sight_radius
        if social is not None:
            if social.shape != coarse.shape:
                raise ValueError(f"social layer of shape {social.shape}, the planning grid's "
                                 f"is {coarse.shape}")
            slowdown = slowdown + self.params.people_slowdown * social
            sight &= social < self.params.people_sight_level
        speed = 1.0 / (1.0 + slowdown)
        phi = np.hypot((cols - gc) * res, (rows - gr) * res) - 0.5 * res
        phi = np.ma.MaskedArray(phi, mask=~passable)
        try:
            tt = skfmm.travel_time(phi, speed, dx=res)
        except ValueError as err:  # the zero contour is masked out
            raise PlanningError("unreachable", f"no path to the goal: {err}") from err
        t = np.ma.filled(tt.astype(float), np.inf)
        if not math.isfinite(t[sr, sc]):
            raise PlanningError(
                "unreachable",
                f"no free path from the robot ({start_xy[0]:.2f}, {start_xy[1]:.2f}) "
                f"to the goal ({goal_xy[0]:.2f}, {goal_xy[1]:.2f})")
        cells = _descend(t, (sr, sc), (gr, gc))
        points = np.array([grid.cell_to_world(r, c) for r, c in cells])
        points[0] = start_xy
        points = np.vstack([points, goal_xy])
        waypoints = self.waypoints(points, sight, grid)
        length = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
        return Path(points, waypoints, length, sight)

    def waypoints(self, points: np.ndarray, passable: np.ndarray, grid: Grid) -> np.ndarray:
        """Cut the path: from the current waypoint, the farthest path point in line of sight and
        within ``waypoint_max_m``; the goal is always the last one."""
        out = []
        i = 0
        cells = [grid.world_to_cell(*p) for p in points]
        n = len(points)
        while i < n - 1:
            j = i + 1
            for k in range(n - 1, i, -1):
                if (np.linalg.norm(points[k] - points[i]) <= self.params.waypoint_max_m
                        and line_of_sight(passable, cells[i], cells[k])):
                    j = k
                    break
            out.append(points[j])
            i = j
        return np.array(out) if out else points[-1:].copy()

    def next_waypoint(self, mask: Grid, waypoints: np.ndarray, index: int,
                      robot_xy: tuple[float, float], sight: np.ndarray | None = None) -> int:
        """The index of the waypoint to steer to from ``robot_xy``, given the current ``index``:
        the farthest one within ``waypoint_max_m`` and in line of sight (else ``index``), moved on
        by one once the robot is within ``waypoint_reached_m`` of it (never past the goal).
        ``sight``: the plan's (`Path.sight`); default the static map's."""
        best = index
        grid = self._prepare(mask)[0]
        for i in range(len(waypoints) - 1, index - 1, -1):
            if (math.hypot(*(waypoints[i] - robot_xy)) <= self.params.waypoint_max_m
                    and (self.visible(mask, robot_xy, tuple(waypoints[i])) if sight is None
                         else line_of_sight(sight, grid.world_to_cell(*robot_xy),
                                            grid.world_to_cell(*waypoints[i])))):
                best = i
                break
        if (best < len(waypoints) - 1
                and math.hypot(*(waypoints[best] - robot_xy)) < self.params.waypoint_reached_m):
            best += 1
        return best

    def visible(self, mask: Grid, a_xy: tuple[float, float], b_xy: tuple[float, float]) -> bool:
        """Whether the segment a-b keeps ``sight_radius_m`` from every obstacle."""
        grid, _, dist = self._prepare(mask)
        return line_of_sight(dist >= self.sight_radius, grid.world_to_cell(*a_xy),
                             grid.world_to_cell(*b_xy))


def _descend(t: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> list[tuple[int, int]]:
    """Steepest descent of the travel time over the 8 neighbours, from ``start`` to the goal."""
    h, w = t.shape
    steps = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]
    r, c = start
    out = [(r, c)]
    for _ in range(h * w):
        if (r, c) == goal:
            break
        best, best_t = None, t[r, c]
        for dr, dc in steps:
            rr, cc = r + dr, c + dc
            if 0 <= rr < h and 0 <= cc < w and t[rr, cc] < best_t:
                best, best_t = (rr, cc), t[rr, cc]
        if best is None:  # a local minimum: the goal's cell region
            break
        r, c = best
        out.append(best)
    return out
