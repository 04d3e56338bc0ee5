"""The episode runners: the social MPC sim-direct and a policy through the env, in an empty
room; the time limit, a collision, the action that commands a given (v, w)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from rl_nav.actions import continuous_to_velocity, discrete_actions
from rl_nav.env import SocialNavEnv
from rl_nav.env_config import load_env_config
from rl_nav.episodes import (
    EpisodeRecord,
    MpcRunner,
    evaluation_scenarios,
    run_policy,
    velocity_to_action,
)
from rl_nav.scenarios import Scenario, ScenarioConfig, generate_scenario
from spring_common.world import World

EMPTY_ROOM = ScenarioConfig(room_width_m=(6.0, 6.0), room_depth_m=(5.0, 5.0), divider_prob=0.0,
                            n_boxes=(0, 0), chair_row_prob=0.0, n_people=(0, 0),
                            goal_weights={"pose": 1.0})


class Steer:
    """A stand-in policy: turn towards the goal input, drive when facing it (discrete pairs)."""

    action_kind = "discrete"

    def act(self, obs: dict[str, np.ndarray]) -> tuple[float, float]:
        angle = float(obs["goal"][1])
        ws = np.array([-0.4, -0.2, -0.1, 0.0, 0.1, 0.2, 0.4])
        return (0.4 if abs(angle) < 0.3 else 0.0), float(ws[np.argmin(abs(ws - 1.5 * angle))])


class Forward:
    action_kind = "discrete"

    def act(self, obs: dict[str, np.ndarray]) -> tuple[float, float]:
        return 0.4, 0.0


@pytest.fixture(scope="module")
def env() -> SocialNavEnv:
    return SocialNavEnv()


@pytest.fixture(scope="module")
def mpc(env) -> MpcRunner:
    return MpcRunner(env)


@pytest.fixture(scope="module")
def room(env):
    return generate_scenario(3, env.robot_radius_m, EMPTY_ROOM)


def check_record(rec: EpisodeRecord, period_s: float) -> None:
    n = rec.steps
    assert rec.t_s.shape == (n + 1,) and rec.poses.shape == (n + 1, 3)
    assert rec.velocities.shape == (n + 1, 2) and rec.commands.shape == (n, 2)
    assert rec.people_xy.shape == (n + 1, len(rec.people_ids), 2)
    assert np.allclose(np.diff(rec.t_s), period_s)
    assert rec.t_s[0] == 0.0 and rec.period_s == period_s


def test_the_mpc_reaches_a_pose_goal_in_an_empty_room(mpc, room, env):
    rec = mpc.run(room, seed=0)
    assert rec.outcome == "success", rec.message
    check_record(rec, 0.1)
    assert math.dist(rec.poses[-1, :2], room.goal[:2]) <= env.cfg.termination.goal_tolerance_m
    assert rec.poses[0].tolist() == pytest.approx(list(room.start))
    assert rec.people_ids == () and rec.controller == "mpc"
    assert np.all(np.abs(rec.commands[:, 0]) <= env.limits.max_linear_mps + 1e-9)
    assert len(rec.global_path) > 1 and np.allclose(rec.global_path[-1], room.goal[:2])
    assert rec.t_s[-1] < 30.0


def test_the_mpc_stops_at_the_env_time_limit(mpc):
    config = load_env_config()
    config = replace(config, termination=replace(config.termination, max_steps=3))
    short = SocialNavEnv(config=config)
    scenario = evaluation_scenarios(1, short.robot_radius_m)[0]
    runner = MpcRunner(short)
    assert runner.navigator is mpc.navigator  # one per configuration: compiled once
    rec = runner.run(scenario)
    assert rec.outcome == "timeout", rec.message
    assert rec.t_s[-1] == pytest.approx(3 * config.control.period_s)  # 6 MPC steps of 0.1 s
    assert rec.people_xy.shape[1] == 5 and np.isfinite(rec.people_xy).all()
    assert set(runner.navigator.memory) == set(rec.people_ids)
    # the next episode, in an empty room, starts with a Navigator that remembers nobody
    runner.run(generate_scenario(3, short.robot_radius_m, EMPTY_ROOM))
    assert not runner.navigator.memory


def test_an_episode_ends_the_same_run_alone_or_after_another(mpc):
    """Nothing of one episode carries over to the next (memory of people, last command, warm
    start, clock): a campaign's episode can be rerun alone."""
    config = load_env_config()
    config = replace(config, termination=replace(config.termination, max_steps=10))
    runner = MpcRunner(SocialNavEnv(config=config))
    first = evaluation_scenarios(1, runner.env.robot_radius_m)[0]  # p0-p4
    other = generate_scenario(5, runner.env.robot_radius_m, ScenarioConfig(n_people=(10, 10)))
    alone = runner.run(first, seed=1)
    runner.run(other, seed=2)
    again = runner.run(first, seed=1)
    assert np.abs(alone.poses[-1, :2] - first.start[:2]).max() > 0.05  # it moved: a real check
    assert np.array_equal(alone.poses, again.poses)
    assert np.array_equal(alone.commands, again.commands)


class Still:
    """A local controller that never moves: the Navigator's progress watchdog must end it."""

    name = "still controller"

    def reset(self) -> None: ...

    def warm_up(self) -> None: ...

    def control(self, inp) -> tuple[float, float]:  # noqa: ANN001 - a ControlInput
        return 0.0, 0.0


def test_the_runner_runs_another_local_controller_inside_its_own_navigator(mpc, room):
    """How the campaign runs the policy (as the RL Navigate server does): the Navigator's own
    ends apply to it, here its progress watchdog."""
    runner = MpcRunner(mpc.env, name="still", controller=Still())
    assert runner.navigator is not mpc.navigator
    rec = runner.run(room, seed=0)
    assert (rec.controller, rec.outcome) == ("still", "unreachable"), rec.message
    assert "no progress" in rec.message and np.all(rec.commands == 0.0)
    stuck_s = runner.cfg.modes.stuck_timeout_s
    assert stuck_s <= rec.t_s[-1] < stuck_s + 1.0


def test_a_policy_through_the_env_reaches_the_goal(env, room):
    rec = run_policy(Steer(), room, env, seed=0, name="steer")
    assert rec.outcome == "success", rec.message
    check_record(rec, env.cfg.control.period_s)
    assert rec.controller == "steer" and rec.commands[:, 0].max() == 0.4


def test_a_policy_driving_into_a_wall_collides_with_static(env, room):
    # the same room, the robot at the centre facing the east wall, the goal behind it
    spec = {**room.spec, "robot": {"pose": [0.0, 0.0, 0.0]}, "places": {"goal": [-2.0, 0.0, 0.0]}}
    facing_wall = Scenario(World.from_dict(spec), spec, (-2.0, 0.0, 0.0), seed=None)
    rec = run_policy(Forward(), facing_wall, env)
    assert (rec.outcome, rec.collided_with) == ("collision", "static"), rec.message
    assert rec.poses[-1, 0] > 2.0 and rec.scenario_seed is None


def test_the_env_action_of_a_command(env):
    for index, (v, w) in enumerate(discrete_actions()):
        assert velocity_to_action(env, v, w) == index
    with pytest.raises(ValueError, match="not one of the 28 discrete pairs"):
        velocity_to_action(env, 0.3, 0.0)
    cont = SocialNavEnv(action="continuous")
    a = velocity_to_action(cont, 0.25, -0.3)
    v, w = continuous_to_velocity(a, cont.v_min, cont.limits.max_linear_mps,
                                  cont.limits.max_angular_radps)
    assert (v, w) == pytest.approx((0.25, -0.3), abs=1e-6)
    with pytest.raises(ValueError, match="build the env with the policy's action kind"):
        run_policy(Steer(), None, cont)


@pytest.mark.parametrize("seed, failure", [
    (20027, "braking at 0.7 m/s while it turned, the robot hit a doorway's jamb"),
    (20385, "held to the final yaw 0.33 m beside the goal, the MPC gave up"),
    (20221, "walkers bound for the other room stood in the doorway for good"),
    (20409, "walkers pushed back from a doorway ringed the goal"),
    (20472, "pressed against a doorway's jamb, the robot stood until the watchdog gave up"),
])
def test_campaign_episodes_traced_when_they_failed_now_succeed(mpc, env, seed, failure):
    """`./spring eval`'s own episodes (its default seeds), each once a failure of the MPC; see
    rl_nav's README for the campaign."""
    result = mpc.run(generate_scenario(seed, env.robot_radius_m, ScenarioConfig()), seed)
    assert result.outcome == "success", f"{seed} ({failure}): {result.outcome}, {result.message}"
