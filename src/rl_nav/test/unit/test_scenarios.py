"""The scenario generator: reproducible from a seed, valid starts and goals, MPC approach poses."""

from __future__ import annotations

import math

import numpy as np
import pytest
from rl_nav.env import shipped_robot
from rl_nav.scenarios import (
    EVALUATION_CONFIG,
    EVALUATION_SEEDS,
    ScenarioConfig,
    clearance_map,
    generate_scenario,
    scenario_social_states,
    standard_evaluation_set,
)
from scipy.ndimage import label
from social_mpc_nav.approach import approach_pose
from social_mpc_nav.social import GroupState, SocialParams

from social_mpc_nav.config import ApproachParams


@pytest.fixture(scope="module")
def radius() -> float:
    return shipped_robot()[0].base_radius_m


def test_same_seed_same_scenario_other_seed_other(radius):
    a, b = generate_scenario(11, radius), generate_scenario(11, radius)
    assert a == b and a.goal == b.goal and a.world.robot_pose == b.world.robot_pose
    assert generate_scenario(12, radius) != a
    # a Generator in the same state gives the same draw too
    assert generate_scenario(np.random.default_rng(11), radius).spec == a.spec


def assert_valid(scenario, radius: float) -> None:
    _, clearance = clearance_map(scenario.world.occupancy())
    for x, y, *_ in (scenario.start, scenario.goal):
        assert clearance(x, y) > radius, (scenario.seed, x, y)
        for p in scenario.world.people:
            assert math.dist((x, y), p.pose[:2]) > radius + 0.25, (scenario.seed, p.id)
    assert math.dist(scenario.start[:2], scenario.goal[:2]) > 0.5


@pytest.mark.parametrize("seed", range(25))
def test_starts_and_goals_are_free(seed, radius):
    scenario = generate_scenario(seed, radius)
    assert_valid(scenario, radius)
    assert len(scenario.world.people) <= 20


def social_targets(scenario):
    states = {s.id: s for s in scenario_social_states(scenario.world)}
    groups = [GroupState.from_members(g.id, [states[m] for m in g.members])
              for g in scenario.world.groups]
    if scenario.goal_kind == "group":
        target = next(g for g in groups if g.id == scenario.target_id)
        members = [states[m] for m in target.members]
    else:
        target = states[scenario.target_id]
        members = [target]
    return target, members, groups, [s for s in states.values() if s not in members]


@pytest.mark.parametrize("kind", ["person", "group"])
def test_person_and_group_goals_are_the_mpc_approach_pose(kind, radius):
    cfg = ScenarioConfig(goal_weights={kind: 1.0}, n_people=(3, 8))
    for seed in range(3):
        scenario = generate_scenario(seed, radius, cfg)
        assert scenario.goal_kind == kind and scenario.target_id is not None
        target, members, groups, others = social_targets(scenario)
        # the same call as the generator's, with no obstacle test: the pose was free anyway
        free_ok = approach_pose(target, members, groups, scenario.start[:2], ApproachParams(),
                                SocialParams(), others, lambda x, y: True)
        assert free_ok.pose is not None
        # the generator's pose is a valid point of that approach circle, the nearest valid
        # segment's centre when obstacles do not cut it
        gx, gy, gyaw = scenario.goal
        cx, cy = free_ok.centre
        assert math.hypot(gx - cx, gy - cy) == pytest.approx(free_ok.radius_m, abs=1e-6)
        assert gyaw == pytest.approx(math.atan2(cy - gy, cx - gx), abs=1e-9)
        assert_valid(scenario, radius)


def test_person_goal_equals_approach_pose_exactly(radius):
    """With the generator's own free-space test the result is identical."""
    cfg = ScenarioConfig(goal_weights={"person": 1.0}, n_people=(2, 4), n_boxes=(0, 0),
                         chair_row_prob=0.0, divider_prob=0.0)
    scenario = generate_scenario(5, radius, cfg)
    target, members, groups, others = social_targets(scenario)
    _, clearance = clearance_map(scenario.world.occupancy())
    need = radius + cfg.robot_clearance_m
    result = approach_pose(target, members, groups, scenario.start[:2], ApproachParams(),
                           SocialParams(), others, lambda x, y: clearance(x, y) > need)
    assert result.pose == pytest.approx(scenario.goal)


def test_standard_evaluation_set(radius):
    scenarios = standard_evaluation_set(radius)
    assert [s.seed for s in scenarios] == list(EVALUATION_SEEDS) and len(scenarios) == 100
    assert all(len(s.world.people) == 5 for s in scenarios)
    motions = {p.motion.type for s in scenarios for p in s.world.people}
    assert motions == {"static", "waypoints", "social_force"}
    assert all(s.goal_kind == "pose" for s in scenarios)
    assert scenarios[7] == generate_scenario(EVALUATION_SEEDS[7], radius, EVALUATION_CONFIG)


def walk_end(person):
    """Where a walker stops and stays: the goal of a social-force walk, the last of waypoints
    without a loop (None: standing, seated, or walking a loop)."""
    motion = person.get("motion")
    if motion is None or (motion["type"] == "waypoints" and motion.get("loop", False)):
        return None
    return tuple(motion["goal"] if motion["type"] == "social_force" else motion["waypoints"][-1])


def blocked(scenario, radius, margin_m=0.1):
    """Whether the start and the goal lie in different parts of the free space that the social
    navigation leaves the robot's centre around everyone who stays put: their intimate space or
    o-space, the robot's radius and the MPC's margin ``margin_m`` (written here from the
    definition, apart from the generator's own check)."""
    cfg = ScenarioConfig()
    grid = scenario.world.occupancy()
    dist, _ = clearance_map(grid)
    free = dist > radius + cfg.robot_clearance_m
    h, w = grid.data.shape
    xs = grid.origin_x + (np.arange(w) + 0.5) * grid.resolution_m
    ys = grid.origin_y + (np.arange(h) + 0.5) * grid.resolution_m
    states = {s.id: s for s in scenario_social_states(scenario.world)}
    gx, gy = scenario.goal[:2]
    margin = radius + margin_m
    reach = cfg.intimate_radius_m + margin
    disks = [(p["pose"][0], p["pose"][1], reach) for p in scenario.spec["people"]
             if "motion" not in p and math.hypot(p["pose"][0] - gx, p["pose"][1] - gy) >= reach]
    disks += [(*end, reach) for p in scenario.spec["people"] if (end := walk_end(p)) is not None]
    for g in scenario.world.groups:
        if g.id != scenario.target_id:
            o = GroupState.from_members(g.id, [states[m] for m in g.members])
            disks.append((o.cx, o.cy, o.radius_m + margin))
    for cx, cy, r in disks:
        free &= (xs[None, :] - cx) ** 2 + (ys[:, None] - cy) ** 2 >= r * r
    parts, _ = label(free)
    a = grid.world_to_cell(*scenario.start[:2])
    b = grid.world_to_cell(gx, gy)
    return not (parts[a] != 0 and parts[a] == parts[b])


def test_a_passage_stays_open_around_people_who_stay_put(radius):
    """Nobody standing or seated, and no group, closes the last way to the goal outside their
    intimate space and o-space; without ``keep_passage`` crowded rooms are often closed."""
    seeds = range(20_000, 20_040)
    crowded = ScenarioConfig(n_people=(12, 20))
    assert not [s for s in seeds if blocked(generate_scenario(s, radius, crowded), radius)]
    # without the margin, a way as wide as the robot's centre counts: closed to the navigation
    bare = ScenarioConfig(n_people=(12, 20), passage_margin_m=0.0)
    assert [s for s in seeds if blocked(generate_scenario(s, radius, bare), radius)]
    loose = ScenarioConfig(n_people=(12, 20), keep_passage=False)
    closed = [s for s in seeds if blocked(generate_scenario(s, radius, loose), radius)]
    assert len(closed) >= 5, closed


def test_no_walk_ends_on_the_goal(radius):
    """A walker who stops at the end of their walk stays there: no walk ends where the robot
    could not reach the goal outside their intimate space (overtaking walkers used to stop 0.5
    m past the goal). Without ``keep_passage``, as before, some do."""
    reach = ScenarioConfig().intimate_radius_m + radius

    def on_goal(config):
        out = []
        for seed in range(20_000, 20_080):
            s = generate_scenario(seed, radius, config)
            out += [(seed, p["id"]) for p in s.spec["people"] if (end := walk_end(p)) is not None
                    and math.dist(end, s.goal[:2]) < reach - 0.05]  # the grid's cell
        return out

    assert on_goal(ScenarioConfig()) == []
    assert len(on_goal(ScenarioConfig(keep_passage=False))) >= 3


def test_no_group_stands_on_the_goal(radius):
    """Only the target group ignores the goal when placed: another group's members keep the
    distance anyone keeps from it."""
    for seed in range(20_000, 20_060):
        s = generate_scenario(seed, radius)
        members = {m for g in s.world.groups if g.id != s.target_id for m in g.members}
        for p in s.world.people:
            if p.id in members:
                assert math.dist(p.pose[:2], s.goal[:2]) > radius + 0.25 + 0.3, (seed, p.id)
