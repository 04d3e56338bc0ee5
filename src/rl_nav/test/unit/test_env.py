"""SocialNavEnv on hand-built scenarios: spaces, seeding, termination, reward terms, observation."""

from __future__ import annotations

import dataclasses
import math

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from rl_nav.actions import discrete_actions
from rl_nav.env import SocialNavEnv, shipped_robot
from rl_nav.env_config import (
    EnvConfig,
    ObservationConfig,
    env_config_from_mapping,
    load_env_config,
)
from rl_nav.scenarios import Scenario, ScenarioConfig
from spring_common.world import World

import rl_nav

SMALL = EnvConfig(observation=ObservationConfig(size_m=3.2, resolution_m=0.1, range_m=1.6))
SENSED = dataclasses.replace(SMALL, observation=dataclasses.replace(
    SMALL.observation, obstacles="range_sensor"))
FINAL = dataclasses.replace(SMALL, observation=dataclasses.replace(SMALL.observation,
                                                                   goal="final"))
FEW = ScenarioConfig(n_people=(2, 3))
STOP = 3                                                   # v = 0, w = 0
FORWARD = int(np.flatnonzero((discrete_actions() == [0.4, 0.0]).all(axis=1))[0])


@pytest.fixture(scope="module")
def robot():
    return shipped_robot()


def make_env(robot, action="discrete", config=SMALL, **kwargs) -> SocialNavEnv:
    return SocialNavEnv(action, config, scenario_config=FEW, robot=robot, **kwargs)


def scenario(goal=(3.0, 0.0, 0.0), robot_pose=(0.0, 0.0, 0.0), people=(), walls=()) -> Scenario:
    """An empty 10 m x 10 m room with the given people (static unless a motion is given)."""
    spec = {"name": "test", "bounds": [-5.0, -5.0, 5.0, 5.0],
            "walls": [{"points": [[-5, -5], [5, -5], [5, 5], [-5, 5], [-5, -5]]}, *walls],
            "robot": {"pose": list(robot_pose)}, "people": list(people)}
    return Scenario(World.from_dict(spec), spec, goal)


def test_registered_with_gymnasium():
    assert rl_nav.ENV_ID == "SpringSocialNav-v0"
    env = gymnasium.make("SpringSocialNav-v0", config=SMALL, scenario_config=FEW)
    obs, _ = env.reset(seed=0)
    assert obs["grid"].shape == (4, 32, 32)


@pytest.mark.parametrize("action", ["discrete", "continuous"])
def test_check_env(robot, action):
    env = make_env(robot, action)
    check_env(env, skip_render_check=True)
    assert isinstance(env.action_space, gymnasium.spaces.Discrete if action == "discrete"
                      else gymnasium.spaces.Box)


def test_continuous_actions_use_the_base_limits(robot):
    _, limits = robot
    env = make_env(robot, "continuous")
    assert env.to_velocity(np.array([1.0, 1.0])) == pytest.approx(
        (limits.max_linear_mps, limits.max_angular_radps))
    assert env.to_velocity(np.array([-1.0, -1.0])) == pytest.approx(
        (0.0, -limits.max_angular_radps))
    reverse = dataclasses.replace(SMALL, control=dataclasses.replace(SMALL.control,
                                                                     allow_reverse=True))
    assert make_env(robot, "continuous", reverse).to_velocity(np.array([-1.0, 0.0]))[0] == \
        pytest.approx(limits.min_linear_mps)


def rollout(env, seed, n=8):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    rng = np.random.default_rng(0)
    for _ in range(n):
        obs, *_ = env.step(int(rng.integers(28)))
        out.append(obs)
    return out


def test_seeded_reset_is_reproducible(robot):
    a, b = make_env(robot), make_env(robot)
    for oa, ob in zip(rollout(a, 3), rollout(b, 3), strict=True):
        np.testing.assert_array_equal(oa["grid"], ob["grid"])
        np.testing.assert_array_equal(oa["goal"], ob["goal"])
    first = a.scenario
    b.reset(seed=4)
    assert b.scenario != first


@pytest.mark.parametrize("what", ["wall", "person"])
def test_collision_ends_the_episode_with_the_penalty(robot, what):
    r = robot[0].base_radius_m
    ahead = r + 0.2
    walls = [{"points": [[ahead, -1.0], [ahead, 1.0]]}] if what == "wall" else []
    people = [{"id": "p0", "pose": [ahead + 0.25, 0.0, math.pi]}] if what == "person" else []
    env = make_env(robot)
    env.reset(seed=0, options={"scenario": scenario((4.0, 0.0, 0.0), people=people,
                                                    walls=walls)})
    for _ in range(20):
        _, reward, terminated, truncated, info = env.step(FORWARD)
        if terminated:
            break
    assert terminated and not truncated and info["collision"] and not info["success"]
    assert info["reward_terms"]["collision"] == -env.cfg.reward.collision_penalty
    assert reward == pytest.approx(sum(info["reward_terms"].values()))


def test_reaching_the_goal_ends_it_with_the_bonus(robot):
    env = make_env(robot)
    env.reset(seed=0, options={"scenario": scenario((0.6, 0.0, 0.0))})
    for _ in range(20):
        _, reward, terminated, _, info = env.step(FORWARD)
        if terminated:
            break
    assert terminated and info["success"] and not info["collision"]
    assert info["distance_to_goal_m"] <= env.cfg.termination.goal_tolerance_m
    assert info["reward_terms"]["success"] == env.cfg.reward.success_bonus


def test_truncation_at_the_step_limit(robot):
    cfg = dataclasses.replace(SMALL, termination=dataclasses.replace(SMALL.termination,
                                                                     max_steps=3))
    env = make_env(robot, config=cfg)
    env.reset(seed=0, options={"scenario": scenario()})
    results = [env.step(STOP) for _ in range(3)]
    assert [r[3] for r in results] == [False, False, True] and not any(r[2] for r in results)


def test_progress_is_positive_toward_the_goal_and_negative_away(robot):
    env = make_env(robot)
    env.reset(seed=0, options={"scenario": scenario((3.0, 0.0, 0.0))})
    before = env.goal_distance
    _, _, _, _, info = env.step(FORWARD)
    gain = before - info["distance_to_goal_m"]
    assert gain > 0.01 and info["reward_terms"]["progress"] == pytest.approx(
        env.cfg.reward.progress * gain)
    env.reset(seed=0, options={"scenario": scenario((-3.0, 0.0, 0.0))})
    assert env.step(FORWARD)[4]["reward_terms"]["progress"] < 0


def test_intimate_and_personal_space_penalties(robot):
    r = robot[0].base_radius_m
    env = make_env(robot)
    rw = env.cfg.reward
    for edge, intimate, personal in ((0.2, (0.45 - 0.2) / 0.45, 1.0),
                                     (0.8, 0.0, (1.2 - 0.8) / (1.2 - 0.45)),
                                     (2.0, 0.0, 0.0)):
        person = {"id": "p0", "pose": [0.0, r + 0.25 + edge, -math.pi / 2]}
        env.reset(seed=0, options={"scenario": scenario((3.0, -2.0, 0.0), people=[person])})
        info = env.step(STOP)[4]
        d = info["min_person_distance_m"]
        assert d == pytest.approx(edge, abs=0.02)
        assert info["reward_terms"]["intimate"] == pytest.approx(-rw.intimate_penalty * intimate,
                                                                 abs=0.05)
        assert info["reward_terms"]["personal"] == pytest.approx(-rw.personal_penalty * personal,
                                                                 abs=0.01)


def test_changing_the_command_costs_smoothness_and_time_always_costs(robot):
    _, limits = robot
    env = make_env(robot)
    env.reset(seed=0, options={"scenario": scenario()})
    terms = env.step(STOP)[4]["reward_terms"]
    assert terms["smoothness"] == 0.0 and terms["time"] == -env.cfg.reward.time_penalty
    terms = env.step(FORWARD)[4]["reward_terms"]
    expected = 0.4 / limits.max_linear_mps  # v range [0, max_linear], w unchanged
    assert terms["smoothness"] == pytest.approx(-env.cfg.reward.smoothness_penalty * expected)
    assert env.step(FORWARD)[4]["reward_terms"]["smoothness"] == 0.0


def test_goal_observation_is_the_geometry(robot):
    env = make_env(robot, config=FINAL)
    obs, _ = env.reset(seed=0, options={"scenario": scenario((3.0, 4.0, 0.0),
                                                             robot_pose=(0.0, 0.0, 0.3))})
    assert obs["goal"][0] == pytest.approx(5.0, abs=1e-5)
    assert obs["goal"][1] == pytest.approx(math.atan2(4.0, 3.0) - 0.3, abs=1e-5)
    obs, _ = env.reset(seed=0, options={"scenario": scenario((-3.0, -0.01, 0.0))})
    assert abs(obs["goal"][1]) == pytest.approx(math.pi, abs=0.01)  # behind, wrapped
    assert obs in env.observation_space


def test_goal_input_is_the_waypoint_of_the_global_path(robot):
    env = make_env(robot)
    waypoint_max = env.planner.params.waypoint_max_m
    # open room: the waypoint lies on the straight line, at most waypoint_max_m ahead
    obs, _ = env.reset(seed=0, options={"scenario": scenario((4.0, 3.0, 0.0))})
    assert obs["goal"][0] == pytest.approx(waypoint_max, abs=0.15)
    # (a path point of the planner's steepest descent, which bends towards the diagonals)
    assert obs["goal"][1] == pytest.approx(math.atan2(3.0, 4.0), abs=0.2)
    # a wall across the room with a door at y in [2, 3]: the input points at the door, not
    # through the wall at the goal behind it
    wall = {"points": [[1.5, -5.0], [1.5, 2.0]]}
    obs, _ = env.reset(seed=0, options={"scenario": scenario((3.5, 0.0, 0.0), walls=[wall])})
    assert obs["goal"][1] > 0.6
    assert env.route_distance(env.last.pose_map) > 3.5 + 1.0  # the way round, not 3.5 m
    # the route distance shrinks as the robot drives towards the waypoint
    before = env.route_distance(env.last.pose_map)
    for _ in range(8):
        obs, *_ = env.step(int(np.flatnonzero((discrete_actions() == [0.0, 0.4]).all(axis=1))[0]))
    for _ in range(10):
        obs, *_ = env.step(FORWARD)
    assert env.route_distance(env.last.pose_map) < before - 0.3


def test_static_obstacles_are_the_map_around_the_robot(robot):
    env = make_env(robot)
    wall = {"points": [[1.0, -1.0], [1.0, 1.0]]}  # 1 m ahead, across
    obs, _ = env.reset(seed=0, options={"scenario": scenario((-3.0, 0.0, 0.0),
                                                             walls=[wall])})
    static = obs["grid"][0]
    res, half = 0.1, 1.6
    col = int((1.0 + half) // res)
    assert static[int(half // res), col - 1: col + 1].max() == 1.0  # on the wall
    assert static[:, : int(half // res)].sum() == 0  # nothing behind the robot
    assert static[int(half // res), : col - 1].max() == 0.0  # free up to it
    # turned by pi/2, the wall is on the robot's right (negative y: low rows)
    obs, _ = env.reset(seed=0, options={"scenario": scenario(
        (-3.0, 0.0, 0.0), robot_pose=(0.0, 0.0, math.pi / 2), walls=[wall])})
    rows = np.nonzero(obs["grid"][0].max(axis=1))[0]
    assert rows.max() < int(half // res)


def test_person_in_front_appears_at_the_right_cell(robot):
    env = make_env(robot, config=SENSED)
    yaw = 0.7
    bx, by = 1.2, 0.05  # in the robot frame: ahead, slightly left
    px, py = bx * math.cos(yaw) - by * math.sin(yaw), bx * math.sin(yaw) + by * math.cos(yaw)
    person = {"id": "p0", "pose": [px, py, 0.0], "motion": {
        "type": "waypoints", "waypoints": [[px + 3 * math.cos(yaw), py + 3 * math.sin(yaw)]],
        "speed_mps": 1.0}}
    obs, _ = env.reset(seed=0, options={"scenario": scenario((-3.0, -3.0, 0.0),
                                                             robot_pose=(0, 0, yaw),
                                                             people=[person])})
    obs, *_ = env.step(STOP)  # the walker moved one control period along the robot's heading
    truth = env.last.people[0]
    tx = (truth.x) * math.cos(yaw) + truth.y * math.sin(yaw)
    ty = -(truth.x) * math.sin(yaw) + truth.y * math.cos(yaw)
    res, half = 0.1, 1.6
    row, col = int((ty + half) // res), int((tx + half) // res)
    people = obs["grid"][1]
    assert people[row, col] == 1.0
    assert people[:, : int(half // res)].sum() == 0  # nobody behind the robot
    rows, cols = np.nonzero(people)
    centre_x = -half + (cols.mean() + 0.5) * res
    centre_y = -half + (rows.mean() + 0.5) * res
    assert (centre_x, centre_y) == pytest.approx((tx, ty), abs=0.06)
    # its velocity in the robot frame: forward, about its speed, nothing sideways
    vx = obs["grid"][2][row, col] * env.cfg.observation.max_person_speed_mps
    vy = obs["grid"][3][row, col] * env.cfg.observation.max_person_speed_mps
    assert vx > 0.2 and abs(vy) < 0.5 * vx
    # the range sensor sees its near surface as occupied, its inside as unknown (channel 0)
    seen = obs["grid"][0][people == 1.0]
    assert (seen == np.float32(0.95)).any() and not (seen == np.float32(0.05)).any()


def test_config_file_is_the_defaults_and_keys_are_checked(tmp_path):
    assert load_env_config() == EnvConfig()
    with pytest.raises(ValueError, match="unknown key 'progres'"):
        env_config_from_mapping({"reward": {"progres": 1.0}})
    with pytest.raises(ValueError, match="reward.time_penalty"):
        env_config_from_mapping({"reward": {"time_penalty": "a lot"}})
    with pytest.raises(ValueError, match="people_source"):
        env_config_from_mapping({"observation": {"people_source": "oracle"}})
    with pytest.raises(ValueError, match="whole number of simulation ticks"):
        env_config_from_mapping({"control": {"period_s": 0.25, "substeps": 2}}).check_rate(50.0)
    path = tmp_path / "env.yaml"
    path.write_text("termination: {max_steps: 50, heading_tolerance_rad: 0.3}\n")
    cfg = load_env_config(path)
    assert cfg.termination.max_steps == 50 and cfg.termination.heading_tolerance_rad == 0.3
