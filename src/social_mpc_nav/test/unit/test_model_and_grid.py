"""The forward model and the obstacle cost."""

from __future__ import annotations

import math

import numpy as np
import pytest
from social_mpc_nav.grid import Grid, bilinear, obstacle_cost, resample, window
from social_mpc_nav.model import rollout, step


def test_step_moves_along_heading_and_turns():
    s = step(np.array([1.0, 2.0, math.pi / 2]), np.array([0.5, 0.2]), 2.0)
    np.testing.assert_allclose(s, [1.0, 3.0, math.pi / 2 + 0.4], atol=1e-12)


def test_rollout_equals_repeated_steps():
    rng = np.random.default_rng(1)
    u = rng.uniform(-1, 1, (15, 2))
    pose = np.array([0.3, -0.2, 0.7])
    states, s = rollout(np, pose, u, 0.2), pose
    for k in range(15):
        s = step(s, u[k], 0.2)
        np.testing.assert_allclose(states[k], s, atol=1e-12)


def test_turning_in_place_keeps_position():
    states = rollout(np, np.zeros(3), np.tile([0.0, 1.0], (10, 1)), 0.1)
    np.testing.assert_allclose(states[:, :2], 0.0)
    assert states[-1, 2] == pytest.approx(1.0)


def test_obstacle_cost_zero_far_away_margin_inside_and_linear_between():
    mask = np.zeros((100, 100), bool)
    mask[:, 50:] = True  # obstacle: x >= 2.5 m
    res, margin = 0.05, 0.4
    cost = obstacle_cost(mask, res, margin)
    assert cost[50, 10] == 0.0  # 2 m away
    assert cost[50, 60] == pytest.approx(margin)  # inside the obstacle
    d = (50 - 45) * res  # cell 45 is 0.25 m from the obstacle's first cell
    assert cost[50, 45] == pytest.approx(margin - d)
    assert np.all(np.diff(cost[50, 30:50]) >= 0)  # grows towards the obstacle


def test_bilinear_is_exact_on_linear_fields_and_clamps():
    ys, xs = np.mgrid[0:20, 0:30]
    data = 2.0 * xs + 3.0 * ys
    origin = (1.0, -1.0)
    x, y = 1.0 + (7.25 + 0.5) * 0.1, -1.0 + (4.5 + 0.5) * 0.1
    assert bilinear(np, data, origin, 0.1, np.array([x]), np.array([y]))[0] == pytest.approx(
        2 * 7.25 + 3 * 4.5)
    far = bilinear(np, data, origin, 0.1, np.array([100.0]), np.array([100.0]))[0]
    assert far == pytest.approx(data[-1, -1], abs=0.1)


def test_window_is_aligned_and_filled_outside():
    g = Grid(np.arange(100.0).reshape(10, 10), 0.0, 0.0, 1.0)
    w = window(g, 1.5, 1.5, (4, 4), fill=-1.0)
    assert w.value(1.5, 1.5) == g.value(1.5, 1.5)
    assert w.value(w.origin_x + 0.5, w.origin_y + 0.5) == -1.0  # cell (-1, -1) of g


def test_resample_rotated_local_grid_into_map_window():
    local = Grid(np.zeros((20, 20)), -1.0, -1.0, 0.1)  # robot-centric, 2 m x 2 m
    local.data[10:12, 15:17] = 100  # 0.5-0.7 m ahead of the robot
    like = Grid(np.zeros((40, 40)), -2.0, -2.0, 0.1)
    out = resample(local, (0.0, 0.0, math.pi / 2), like, fill=-1)  # robot faces +y
    assert out[like.world_to_cell(-0.1, 0.6)] == 100  # ahead = +y in map, left = -x
    assert out[like.world_to_cell(0.6, 0.05)] == 0
    assert out[like.world_to_cell(1.8, 1.8)] == -1  # beyond the local grid
