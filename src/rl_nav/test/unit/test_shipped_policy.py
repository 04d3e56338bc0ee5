"""The shipped policy (policies/default.zip): its card and settings, and what it does in seeded
episodes: reaches goals in an empty room, and passes a standing person on either side without
touching them."""

from __future__ import annotations

import math

import pytest
import yaml
from rl_nav.env import SocialNavEnv, shipped_robot
from rl_nav.episodes import SUCCESS, run_policy
from rl_nav.metrics import episode_metrics
from rl_nav.policy import DEFAULT_POLICY, Policy
from rl_nav.scenarios import Scenario
from spring_common.world import World

ROOM = {"name": "test", "bounds": [-5.0, -5.0, 5.0, 5.0],
        "walls": [{"points": [[-5, -5], [5, -5], [5, 5], [-5, 5], [-5, -5]]}]}


def scenario(goal, start, people=()) -> Scenario:
    spec = {**ROOM, "robot": {"pose": list(start)}, "people": list(people)}
    return Scenario(World.from_dict(spec), spec, goal)


@pytest.fixture(scope="module")
def policy() -> Policy:
    return Policy.load(DEFAULT_POLICY)


@pytest.fixture(scope="module")
def env(policy) -> SocialNavEnv:
    return SocialNavEnv(policy.action_kind, policy.env_config, robot=shipped_robot())


def test_the_card_says_how_it_was_made(policy):
    settings = yaml.safe_load(DEFAULT_POLICY.with_suffix(".yaml").read_text())
    for key in ("algo", "steps", "seed", "n_envs", "timesteps", "wall_time_s", "scenario",
                "hyperparameters"):
        assert key in settings, key
    assert settings["wall_time_s"] <= 3600, "trained within an hour"
    card = DEFAULT_POLICY.with_suffix(".md").read_text()
    assert policy.algo in card.lower() and "success" in card.lower()
    assert DEFAULT_POLICY.with_name("default_curve.png").stat().st_size > 1000


@pytest.mark.parametrize("goal, start", [
    ((3.0, 0.0, 0.0), (-1.0, 0.0, 0.0)),
    ((2.0, 3.0, 0.0), (-2.0, -3.0, 1.0)),
    ((-3.0, 2.0, 0.0), (2.0, -1.0, math.pi)),
])
def test_reaches_the_goal_in_an_empty_room(policy, env, goal, start):
    record = run_policy(policy, scenario(goal, start), env, seed=0)
    assert record.outcome == SUCCESS, record.message


@pytest.mark.parametrize("side", [-0.6, -0.3, 0.0, 0.3, 0.6])
def test_passes_a_standing_person_on_either_side_without_touching_them(policy, env, side):
    """A person stands on the way, facing the robot, ``side`` m off the line (negative: right of
    the robot). (The previous policy waited in front of anyone on or left of its line; this
    one passes on both sides.) A standing person is static and the episode noiseless, so one
    seed says all."""
    person = {"id": "p0", "pose": [0.5, side, math.pi]}
    record = run_policy(policy, scenario((3.5, 0.0, 0.0), (-3.0, 0.0, 0.0), [person]), env,
                        seed=0)
    assert record.outcome == SUCCESS, record.message
    assert episode_metrics(record)["min_distance_people_m"] > 0.2  # edge to edge
