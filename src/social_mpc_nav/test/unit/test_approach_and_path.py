"""Approach poses around people and groups; the fast-marching global path."""

from __future__ import annotations

import math

import numpy as np
import pytest
from social_mpc_nav.approach import approach_pose
from social_mpc_nav.global_path import GlobalPlanner, PlanningError
from social_mpc_nav.grid import line_of_sight
from social_mpc_nav.social import (
    GroupState,
    PersonState,
    in_field_of_view,
    pack_groups,
    pack_people,
    social_cost,
    social_grid,
)

from social_mpc_nav.config import PlannerParams


def f_soc(x, y, people, groups, config):
    return social_cost(np, np.array([x]), np.array([y]), pack_people(people, 8),
                       pack_groups(groups, 4), config.social)[0]


@pytest.mark.parametrize("robot_xy", [(3.0, 0.5), (-2.0, 2.0), (0.5, -3.0)])
def test_person_approach_on_circle_in_view_outside_personal_space(config, robot_xy):
    person = PersonState(1.0, -0.5, 0.8, id="p")
    other = PersonState(2.2, 0.6, -2.0, id="q")
    res = approach_pose(person, [person], [], robot_xy, config.approach, config.social, [other])
    x, y, yaw = res.pose
    assert math.hypot(x - 1.0, y + 0.5) == pytest.approx(config.approach.person_distance_m)
    assert in_field_of_view(person, x, y, config.approach.fov_rad)
    assert f_soc(x, y, [person, other], [], config) <= config.approach.lambda_trg
    assert math.cos(yaw - math.atan2(-0.5 - y, 1.0 - x)) == pytest.approx(1.0)  # faces the person


def test_group_approach_in_everyones_view_outside_the_o_space(config):
    members = [PersonState(math.cos(a), math.sin(a), a + math.pi, id=f"m{i}")
               for i, a in enumerate((0.0, 2 * math.pi / 3, 4 * math.pi / 3))]
    group = GroupState.from_members("g", members)
    res = approach_pose(group, members, [group], (-4.0, 0.3), config.approach, config.social)
    x, y, yaw = res.pose
    assert math.hypot(x, y) == pytest.approx(group.radius_m + config.approach.group_margin_m)
    assert all(in_field_of_view(m, x, y, config.approach.fov_rad) for m in members)
    assert f_soc(x, y, members, [group], config) <= config.approach.lambda_trg
    assert math.cos(yaw - math.atan2(-y, -x)) == pytest.approx(1.0)
    # between the two members facing the robot's side, not behind anyone
    assert x < 0


def test_no_valid_segment_gives_a_reason(config):
    person = PersonState(0, 0, 0, id="p")
    crowd = [PersonState(1.1 * math.cos(a), 1.1 * math.sin(a), a, id=f"c{i}")
             for i, a in enumerate(np.linspace(-1.5, 1.5, 7))]
    res = approach_pose(person, [person], [], (3, 0), config.approach, config.social, crowd)
    assert res.pose is None
    assert "social space" in res.reason


def test_obstacles_remove_approach_points(config):
    person = PersonState(0, 0, 0, id="p")
    res = approach_pose(person, [person], [], (3, 0), config.approach, config.social,
                        is_free=lambda x, y: y > 0.3)
    assert res.pose[1] > 0.3


def test_global_path_avoids_obstacles_and_waypoints_are_visible(box_world, bounds):
    mask = box_world(blocks=((-0.5, -3.0, 0.5, 1.5),))  # a wall with a gap in the north
    planner = GlobalPlanner(PlannerParams(), bounds.radius_m)
    start, goal = (-3.0, -1.0), (3.0, -1.0)
    path = planner.plan(mask, start, goal)
    assert path.points[0] == pytest.approx(start) and path.points[-1] == pytest.approx(goal)
    assert path.points[:, 1].max() > 1.5  # through the gap
    for x, y in path.points[1:-1]:
        r, c = mask.world_to_cell(x, y)
        assert not mask.data[r, c]
    assert path.length_m > 6.0
    prev = start
    for wp in path.waypoints:
        assert planner.visible(mask, prev, tuple(wp)), (prev, wp)
        assert math.dist(prev, wp) <= PlannerParams().waypoint_max_m + 1e-9
        prev = tuple(wp)
    assert tuple(path.waypoints[-1]) == pytest.approx(goal)


def test_goal_in_a_wall_is_invalid_and_enclosed_goal_unreachable(box_world, bounds):
    planner = GlobalPlanner(PlannerParams(), bounds.radius_m)
    mask = box_world(blocks=((-0.5, -3.0, 0.5, 3.0),))  # splits the room in two
    with pytest.raises(PlanningError, match="inside an obstacle") as err:
        planner.plan(mask, (-3.0, 0.0), (0.0, 0.0))
    assert err.value.kind == "invalid"
    with pytest.raises(PlanningError, match="no free path") as err:
        planner.plan(mask, (-3.0, 0.0), (3.0, 0.0))
    assert err.value.kind == "unreachable"
    with pytest.raises(PlanningError, match="closer than the robot's radius"):
        planner.plan(mask, (-3.0, 0.0), (-0.6, 0.0))


def test_path_across_the_waiting_room(room_maps, bounds, waiting_room):
    mask, _ = room_maps
    planner = GlobalPlanner(PlannerParams(), bounds.radius_m)
    goal = waiting_room.places["entrance"]
    path = planner.plan(mask, (-5.0, 1.0), goal[:2])
    # through the doorway region, never within the robot's radius of a wall
    grid, coarse, dist = planner._prepare(mask)
    for x, y in path.points[5:-1]:
        assert dist[grid.world_to_cell(x, y)] >= bounds.radius_m - 1e-9


def _segment_clearance(planner, mask, a, b) -> float:
    """The least distance to an obstacle along the segment a-b (the planner's grid)."""
    grid, _, dist = planner._prepare(mask)
    n = max(int(math.dist(a, b) / 0.02), 1)
    return min(dist[grid.world_to_cell(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n)]
               for k in range(n + 1))


def test_waypoint_shortcuts_keep_the_sight_radius_from_a_door_jamb(box_world, bounds, config):
    # a wall at x = 0 with a 1.0 m doorway; start and goal diagonally across it
    mask = box_world(blocks=((-0.05, -3.0, 0.05, -0.3), (-0.05, 0.7, 0.05, 3.0)))
    start, goal = (-2.5, 2.0), (2.5, -2.0)
    margin = bounds.radius_m + config.mpc.inflation_m
    plain = GlobalPlanner(PlannerParams(), bounds.radius_m)
    wary = GlobalPlanner(PlannerParams(), bounds.radius_m, sight_radius_m=margin)

    def least(planner):
        path = planner.plan(mask, start, goal)
        points = [start, *map(tuple, path.waypoints)]
        pairs = zip(points, points[1:], strict=False)
        return min(_segment_clearance(planner, mask, a, b) for a, b in pairs)

    assert least(plain) < margin - 0.05  # the shortcut grazes a jamb
    assert least(wary) >= margin - 0.1 - 1e-9  # within a cell of the MPC's margin


def test_a_social_layer_takes_the_path_around_someone_standing_on_it(box_world, bounds, config):
    mask = box_world(10.0, 8.0)
    person = PersonState(0.0, 0.0, math.pi, id="p")  # on the straight line, facing the start
    planner = GlobalPlanner(PlannerParams(people_slowdown=8.0), bounds.radius_m)
    grid = planner.planning_grid(mask)
    layer = social_grid(pack_people([person], 1), pack_groups([], 1), config.social,
                        grid.origin_x, grid.origin_y, grid.resolution_m, grid.data.shape)
    start, goal = (-3.0, 0.0), (3.0, 0.0)

    def closest(path):
        return min(math.hypot(x, y) for x, y in path.points)

    assert closest(planner.plan(mask, start, goal)) < 0.2
    around = planner.plan(mask, start, goal, layer)
    assert closest(around) > bounds.radius_m + config.modes.intimate_radius_m
    for a, b in zip([start, *map(tuple, around.waypoints)], around.waypoints, strict=False):
        assert line_of_sight(around.sight, grid.world_to_cell(*a), grid.world_to_cell(*b))
    with pytest.raises(ValueError, match="shape"):
        planner.plan(mask, start, goal, layer[:-1])


def test_kept_out_cells_are_obstacles_the_path_keeps_the_mpcs_margin_from(box_world, bounds):
    """A disk kept out on the straight line: the path goes around it, its centre at least
    ``sight_radius_m`` (base radius + the MPC's margin) from the disk; without it, straight on."""
    mask = box_world(10.0, 8.0)
    planner = GlobalPlanner(PlannerParams(), bounds.radius_m, sight_radius_m=bounds.radius_m + 0.1)
    grid = planner.planning_grid(mask)
    h, w = grid.data.shape
    xs = grid.origin_x + (np.arange(w) + 0.5) * grid.resolution_m
    ys = grid.origin_y + (np.arange(h) + 0.5) * grid.resolution_m
    disk = xs[None, :] ** 2 + ys[:, None] ** 2 < 0.55**2
    start, goal = (-3.0, 0.0), (3.0, 0.0)
    nearest = lambda path: min(math.hypot(x, y) for x, y in path.points)  # noqa: E731
    assert nearest(planner.plan(mask, start, goal)) < 0.2
    around = planner.plan(mask, start, goal, keep_out=disk)
    assert nearest(around) >= 0.55 + bounds.radius_m + 0.1 - grid.resolution_m
    assert around.length_m < 6.0 + 1.5  # around, not far away
    with pytest.raises(ValueError, match="keep-out cells of shape"):
        planner.plan(mask, start, goal, keep_out=disk[:-1])
    wall = np.zeros_like(disk)
    wall[:, w // 2] = True  # kept out across the whole hall: no way around
    with pytest.raises(PlanningError, match="no path|no free path"):
        planner.plan(mask, start, goal, keep_out=wall)
