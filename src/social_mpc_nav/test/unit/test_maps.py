"""The map update (ROS-free): dynamic obstacles of /slam/grid_map in the MPC's obstacle cost,
and the published /slam/local_static_cost_map being the cost the MPC optimises over."""

from __future__ import annotations

import math

import numpy as np
import pytest
from social_mpc_nav.grid import Grid
from social_mpc_nav.mpc import make_solver
from social_mpc_nav.navigator import Goal, Mode, Target, describe_goal
from social_mpc_nav.social import PersonState

from social_mpc_nav import maps, social

ROBOT = (-1.0, -0.5, math.pi / 2)  # facing +y
AHEAD_M = 1.5  # the dynamic obstacle: a 0.3 m box this far ahead of the robot


def local_grid_with_box(size_m: float = 6.0, res: float = 0.05) -> Grid:
    """A robot-centric /slam/grid_map (base frame, x forward): free, a box AHEAD_M ahead and a
    person's disc 1 m to the left (which the person removal must clear)."""
    n = int(round(size_m / res))
    data = np.zeros((n, n), np.int16)
    xs = -size_m / 2 + (np.arange(n) + 0.5) * res
    gx, gy = np.meshgrid(xs, xs)
    data[(np.abs(gx - AHEAD_M) < 0.15) & (np.abs(gy) < 0.15)] = 100
    data[np.hypot(gx, gy - 1.0) < 0.25] = 100
    return Grid(data, -size_m / 2, -size_m / 2, res)


@pytest.fixture()
def scene(box_world, bounds, config):
    mask = box_world(30.0, 6.0)  # longer than the 12 m window
    margin = bounds.radius_m + config.mpc.inflation_m
    static_cost = maps.static_obstacles(mask, margin)
    # the person 1 m to the robot's left (robot faces +y: left is -x)
    person = PersonState(ROBOT[0] - 1.0, ROBOT[1], 0.0, id="p")
    win = maps.map_window(mask, ROBOT[0], ROBOT[1], config.mpc.window_m)
    dyn = maps.dynamic_obstacles(local_grid_with_box(), ROBOT, win, [person])
    obstacles = maps.mpc_obstacles(static_cost, win, dyn, margin)
    return mask, static_cost, win, dyn, obstacles, person, margin


def test_a_dynamic_obstacle_is_in_the_mpc_cost_and_people_are_not(scene):
    _, static_cost, _, _, obstacles, person, margin = scene
    box = (ROBOT[0], ROBOT[1] + AHEAD_M)  # ahead of a robot facing +y
    assert static_cost.value(*box) == 0.0, "the box must not be a static obstacle"
    assert obstacles.value(*box) == pytest.approx(margin), "dynamic box missing from F_obs"
    assert obstacles.value(person.x, person.y) == 0.0, "the person's cells must be removed"
    far = (12.0, 2.85)  # next to the wall, outside the window: the static cost
    assert static_cost.value(*far) > 0.0
    assert obstacles.value(*far) == pytest.approx(static_cost.value(*far))


def test_the_published_cost_map_is_the_cost_the_mpc_samples(scene, config, bounds):
    mask, static_cost, win, dyn, obstacles, person, margin = scene
    packed = social.pack_people([person], config.mpc.max_people, config.social.sitting_scale)
    groups = social.pack_groups([], config.mpc.max_groups)
    solver = make_solver(config.mpc, config.social, bounds, config.modes.intimate_radius_m)
    reach = solver.obj.reach
    out = maps.local_maps(ROBOT, win, dyn, obstacles, packed, groups, config.social,
                          bounds.radius_m, margin, reach, config.node.local_map_size_m)
    cost_map = out["local_static_cost_map"]
    size = int(round(config.node.local_map_size_m / mask.resolution_m))
    assert cost_map.shape == (size, size)
    assert ((cost_map.data >= 0) & (cost_map.data <= 100)).all()
    # the dynamic box is in it (the static-only map had 0 there) ...
    box = (ROBOT[0], ROBOT[1] + AHEAD_M)
    assert cost_map.value(*box) == pytest.approx(100.0)
    assert out["obstacle_map"].value(*box) == 100.0
    assert out["local_static_raw_map"].value(*box) == 0.0
    # ... and so is the person's intimate-space disk (not an obstacle in obstacle_map)
    assert cost_map.value(person.x, person.y) == pytest.approx(100.0)
    assert out["obstacle_map"].value(person.x, person.y) == 0.0
    # every cell: the solver's own window of F_obs plus the disks, scaled by 100 / margin
    w = solver.obstacle_window(obstacles, ROBOT[0], ROBOT[1])
    rng = np.random.default_rng(0)
    for r, c in rng.integers(0, size, (200, 2)):
        x, y = cost_map.cell_to_world(int(r), int(c))
        disk = max(0.0, reach - math.hypot(x - person.x, y - person.y))
        want = min(100.0, 100.0 * (w.value(x, y) + disk) / margin)
        assert cost_map.data[r, c] == pytest.approx(want, abs=1e-3), (x, y)
    assert (out["local_map"].data == np.maximum(out["local_static_raw_map"].data,
                                                out["obstacle_map"].data)).all()
    assert out["local_social_cost_map"].value(person.x + 0.3, person.y) > 20.0


def test_outside_the_map_counts_as_an_obstacle(box_world, bounds, config):
    mask = box_world(4.0, 4.0)
    margin = bounds.radius_m + config.mpc.inflation_m
    win = maps.map_window(mask, 0.0, 0.0, config.mpc.window_m)  # 12 m window, 4 m map
    assert win.value(5.0, 0.0) == 1.0 and win.value(0.0, 0.0) == 0.0
    obstacles = maps.mpc_obstacles(maps.static_obstacles(mask, margin), win,
                                   np.zeros(win.shape, bool), margin)
    assert obstacles.shape == mask.shape


@pytest.mark.parametrize(("goal", "text"), [
    (Goal(Target.GROUP, Mode.JOIN, "g1"), "join group 'g1'"),
    (Goal(Target.PERSON, Mode.GO_TO, "p1"), "join person 'p1'"),
    (Goal(Target.PERSON, Mode.FOLLOW, "p5"), "follow person 'p5'"),
    (Goal(Target.PERSON, Mode.GUIDE, "p7", (2.5, 2.9, 1.57)), "guide person 'p7' to (2.50, 2.90)"),
    (Goal(Target.POSE, Mode.GO_TO, pose=(-3.8, -2.0, 0.0)), "go to (-3.80, -2.00)"),
])
def test_the_base_claim_describes_the_goal(goal, text):
    assert describe_goal(goal) == text
