"""The navigation's maps (ROS-free): the obstacle cost the MPC optimises over, and the /slam/* maps.

One map update (the node runs it at ``map_rate_hz``):

1. ``static_obstacles(mask, r)``: ``F_obs`` of ``/map``'s obstacles (on every ``/map``).
2. ``map_window(mask, x, y, window_m)``: the static mask around the robot (outside: obstacle).
3. ``dynamic_obstacles(local, pose, window, people)``: ``/slam/grid_map``'s occupied cells on
   that window, people removed (the social cost and the intimate disks handle them).
4. ``mpc_obstacles(static_cost, window, dynamic, r)``: ``F_obs`` of static and dynamic obstacles
   in the window, the static ``F_obs`` elsewhere: the ``obstacles`` of `navigator.Observation`,
   which the MPC cuts its fixed-size window from and samples bilinearly.
5. ``local_maps(...)``: the ``/slam/*`` maps, ``local_map_size_m`` around the robot, 0..100.

``F_obs`` (see `grid`) is ``r - d`` within the margin ``r`` (base radius + inflation) of an
obstacle, ``r`` on it. The MPC adds each person's intimate space as an obstacle disk,
``max(0, R - |p - q|)`` with ``R`` = intimate radius + base radius + inflation: `controller_cost`
is that sum, the obstacle cost as the controller sees it (people where they are now; the fast
solver moves them along their predicted path during the horizon).

Example::

    win = map_window(mask, x, y, 12.0)
    obstacles = mpc_obstacles(static_cost, win, dynamic_obstacles(local, pose, win, people), r)
    f = controller_cost(obstacles, packed_people, reach_m, win)   # metres, on win's cells
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from social_mpc_nav import social
from social_mpc_nav.grid import Grid, distance_to_obstacles, obstacle_cost, resample, window
from social_mpc_nav.social import PersonState, SocialParams

DYNAMIC_CLEAR_M = 0.5  # cells of /slam/grid_map within this of a tracked person are theirs (m)
OCCUPIED = 50  # /slam/grid_map values from this up are occupied (nav_msgs/OccupancyGrid 0..100)

MAP_NAMES = ("local_static_raw_map", "obstacle_map", "local_map", "local_static_cost_map",
             "local_social_cost_map", "global_map")


def static_obstacles(mask: Grid, margin_m: float) -> Grid:
    """``F_obs`` (m, float32) of a boolean obstacle mask, on its cells."""
    cost = obstacle_cost(mask.data, mask.resolution_m, margin_m).astype(np.float32)
    return Grid(cost, mask.origin_x, mask.origin_y, mask.resolution_m)


def dilated(mask: Grid, radius_m: float) -> Grid:
    """The mask's obstacles grown by ``radius_m`` (bool): where the base centre may not be."""
    grown = distance_to_obstacles(np.asarray(mask.data) > 0.5, mask.resolution_m) < radius_m
    return Grid(grown, mask.origin_x, mask.origin_y, mask.resolution_m)


def map_window(mask: Grid, x: float, y: float, window_m: float) -> Grid:
    """The static mask (1.0 obstacle, 0.0 free, float32) in a square of ``window_m`` around
    (x, y), aligned with its cells; outside the map counts as an obstacle."""
    shape = (int(round(window_m / mask.resolution_m)),) * 2
    data = Grid(np.asarray(mask.data, np.float32), mask.origin_x, mask.origin_y,
                mask.resolution_m)
    return window(data, x, y, shape, fill=1.0)


def dynamic_obstacles(local: Grid, local_pose: tuple[float, float, float], like: Grid,
                      people: Iterable[PersonState], clear_m: float = DYNAMIC_CLEAR_M
                      ) -> np.ndarray:
    """Occupied cells (bool, ``like``'s shape) of a robot-centric occupancy grid ``local``
    (values 0..100, -1 unknown; its frame's pose in map ``local_pose``), resampled onto ``like``;
    cells within ``clear_m`` of a tracked person are left out (they are the person)."""
    occupied = resample(local, local_pose, like, fill=0) >= OCCUPIED
    people = list(people)
    if people:
        h, w = like.shape
        xs = like.origin_x + (np.arange(w) + 0.5) * like.resolution_m
        ys = like.origin_y + (np.arange(h) + 0.5) * like.resolution_m
        gx, gy = np.meshgrid(xs, ys)
        for p in people:
            occupied &= (gx - p.x) ** 2 + (gy - p.y) ** 2 > clear_m**2
    return occupied


def mpc_obstacles(static_cost: Grid, win_mask: Grid, dynamic: np.ndarray, margin_m: float
                  ) -> Grid:
    """``F_obs`` for the MPC: of static and ``dynamic`` obstacles inside ``win_mask``'s window
    (both on its cells), the static cost elsewhere; on ``static_cost``'s cells (the window must
    be aligned with them, as `map_window` cuts it)."""
    both = (np.asarray(win_mask.data) > 0.5) | dynamic
    cost = obstacle_cost(both, win_mask.resolution_m, margin_m).astype(np.float32)
    full = np.array(static_cost.data, np.float32, copy=True)
    res = static_cost.resolution_m
    r0 = int(round((win_mask.origin_y - static_cost.origin_y) / res))
    c0 = int(round((win_mask.origin_x - static_cost.origin_x) / res))
    (h, w), (wh, ww) = full.shape, cost.shape
    rs, re, cs, ce = max(r0, 0), min(r0 + wh, h), max(c0, 0), min(c0 + ww, w)
    if rs < re and cs < ce:
        full[rs:re, cs:ce] = cost[rs - r0:re - r0, cs - c0:ce - c0]
    return Grid(full, static_cost.origin_x, static_cost.origin_y, res)


def paint_disks(grid: Grid, people: np.ndarray, reach: float, groups: np.ndarray | None = None,
                margin: float = 0.0, group_sigma_scale: float = 1.0) -> np.ndarray:
    """``grid``'s values plus ``max(0, R - d)`` around each active person of ``people`` (packed
    by `social.pack_people`, ``R`` = ``reach``) and each active group of ``groups`` (packed by
    `social.pack_groups`, ``R`` = members' radius + ``margin``): the MPC's people-as-obstacles
    terms, on ``grid``'s cells."""
    data = np.array(grid.data, dtype=np.float32, copy=True)
    disks = [(p[social.PX], p[social.PY], reach) for p in people[people[:, social.PMASK] > 0]]
    if groups is not None:
        disks += [(g[social.GX], g[social.GY], g[social.GSIGMA] / group_sigma_scale + margin)
                  for g in groups[groups[:, social.GMASK] > 0]]
    res = grid.resolution_m
    for x, y, radius in disks:
        k = int(math.ceil(radius / res)) + 1
        r, c = grid.world_to_cell(x, y)
        r0, r1 = max(r - k, 0), min(r + k + 1, data.shape[0])
        c0, c1 = max(c - k, 0), min(c + k + 1, data.shape[1])
        if r0 < r1 and c0 < c1:
            ys = grid.origin_y + (np.arange(r0, r1) + 0.5) * res
            xs = grid.origin_x + (np.arange(c0, c1) + 0.5) * res
            d = np.hypot(xs[None, :] - x, ys[:, None] - y)
            data[r0:r1, c0:c1] += np.maximum(radius - d, 0.0)
    return data


def cut_like(grid: Grid, like: Grid, fill: float) -> np.ndarray:
    """``grid``'s values on ``like``'s cells (both aligned on the same lattice), ``fill``
    outside ``grid``."""
    res = grid.resolution_m
    r0 = int(round((like.origin_y - grid.origin_y) / res))
    c0 = int(round((like.origin_x - grid.origin_x) / res))
    (h, w), (lh, lw) = grid.shape, like.shape
    out = np.full((lh, lw), fill, np.float32)
    rs, re, cs, ce = max(r0, 0), min(r0 + lh, h), max(c0, 0), min(c0 + lw, w)
    if rs < re and cs < ce:
        out[rs - r0:re - r0, cs - c0:ce - c0] = grid.data[rs:re, cs:ce]
    return out


def controller_cost(obstacles: Grid, people: np.ndarray, reach_m: float, like: Grid,
                    groups: np.ndarray | None = None, margin_m: float = 0.0,
                    group_sigma_scale: float = 1.0) -> Grid:
    """The obstacle cost the MPC optimises over (m), on ``like``'s cells: ``F_obs`` of static
    and dynamic obstacles (``obstacles``; outside it the highest cost, as the solver cuts its
    window) plus the intimate-space disk ``max(0, reach_m - d)`` of each packed person and the
    o-space disk (members' radius + ``margin_m``) of each packed group."""
    cut = Grid(cut_like(obstacles, like, float(np.max(obstacles.data, initial=0.0))),
               like.origin_x, like.origin_y, like.resolution_m)
    return Grid(paint_disks(cut, people, reach_m, groups, margin_m, group_sigma_scale),
                cut.origin_x, cut.origin_y, cut.resolution_m)


def local_maps(robot: tuple[float, float, float], win_mask: Grid, dynamic: np.ndarray,
               obstacles: Grid, people: np.ndarray, groups: np.ndarray,
               social_params: SocialParams, radius_m: float, margin_m: float, reach_m: float,
               size_m: float) -> dict[str, Grid]:
    """The local ``/slam/*`` maps (all but ``global_map``), ``size_m`` around the robot on the
    window's cells, values 0..100 (see the package README's table):

    - ``local_static_raw_map``: static obstacles dilated by the base radius (100 / 0);
    - ``obstacle_map``: dynamic obstacles (``dynamic``, people removed) (100 / 0);
    - ``local_map``: the max of the two;
    - ``local_static_cost_map``: `controller_cost`, ``100 F / margin_m`` clipped to 100;
    - ``local_social_cost_map``: ``F_soc`` (people now), ``100 F_soc / max(A, w_g)``.

    ``people``/``groups`` packed as the MPC gets them."""
    x, y = robot[0], robot[1]
    size = (int(round(size_m / win_mask.resolution_m)),) * 2
    local = window(win_mask, x, y, size, fill=1.0)
    dyn = window(Grid(dynamic.astype(np.float32), win_mask.origin_x, win_mask.origin_y,
                      win_mask.resolution_m), x, y, size, 0.0).data > 0.5
    raw = dilated(local, radius_m).data

    def on_local(values: np.ndarray) -> Grid:
        return Grid(np.clip(values, 0.0, 100.0), local.origin_x, local.origin_y,
                    local.resolution_m)

    f_obs = controller_cost(obstacles, people, reach_m, local, groups, margin_m,
                            social_params.group_sigma_scale)
    soc = social.social_grid(people, groups, social_params, local.origin_x, local.origin_y,
                             local.resolution_m, size)
    peak = max(social_params.amplitude, social_params.group_weight)
    return {
        "local_static_raw_map": on_local(100.0 * raw),
        "obstacle_map": on_local(100.0 * dyn),
        "local_map": on_local(100.0 * (raw | dyn)),
        "local_static_cost_map": on_local(100.0 * f_obs.data / margin_m),
        "local_social_cost_map": on_local(100.0 * soc / peak),
    }
