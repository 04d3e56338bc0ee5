"""RLController: the observation it feeds the policy, its command's bounds and timing, and the
Navigator driving with it (a scripted pursuit policy: the plumbing, whatever a policy learnt)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from rl_nav.env import BRINGUP, shipped_robot
from rl_nav.env_config import EnvConfig, ObservationConfig
from rl_nav.local_controller import TRAINED_PERSON_RADIUS_M, RLController
from rl_nav.observation import ObservationBuilder
from social_mpc_nav.grid import Grid, obstacle_cost
from social_mpc_nav.local_control import ControlInput
from social_mpc_nav.navigator import Goal, Mode, Navigator, Observation, Status, Target
from social_mpc_nav.sim_direct import run_navigator
from social_mpc_nav.social import PersonState
from spring_common.world import load_world

from social_mpc_nav.config import NavConfig, RobotBounds

DT = 0.1  # the Navigator's step (node.rate_hz 10)


class ScriptedPolicy:
    """Stands in for `rl_nav.policy.Policy`: ``decide(obs) -> (v, w)``, every observation kept."""

    algo, action_kind = "scripted", "continuous"

    def __init__(self, decide, env_config: EnvConfig | None = None) -> None:
        self.decide, self.observations = decide, []
        self.env_config = env_config if env_config is not None else EnvConfig()

    def act(self, observation):
        self.observations.append(observation)
        return self.decide(observation)


def pursuit(obs) -> tuple[float, float]:
    """Turn toward the goal input, drive when facing it (the discrete actions' speeds)."""
    distance, angle = (float(v) for v in obs["goal"])
    w = float(np.clip(angle, -0.4, 0.4))
    return (min(0.4, distance) if abs(angle) < 0.4 else 0.0), w


@pytest.fixture(scope="module")
def bounds() -> RobotBounds:
    model, limits = shipped_robot()
    return RobotBounds.from_robot(limits, model.base_radius_m)


@pytest.fixture(scope="module")
def room(bounds):
    """(mask, F_obs) of spring_bringup's empty_room (10 m x 10 m, walls only)."""
    occ = load_world(BRINGUP / "worlds" / "empty_room.yaml").occupancy()
    mask = Grid(occ.data >= 50, occ.origin_x, occ.origin_y, occ.resolution_m)
    margin = bounds.radius_m + NavConfig().mpc.inflation_m
    return mask, Grid(obstacle_cost(mask.data, mask.resolution_m, margin), mask.origin_x,
                      mask.origin_y, mask.resolution_m)


def run(nav: Navigator, room, start, goal: Goal, people=(), steps=600):
    """The Navigator in closed loop with the unicycle at 10 Hz; (outcome, poses)."""

    def observe(t, pose):
        return Observation(t, pose, {p.id: p for p in people}, {}, *room)

    outcome, trace = run_navigator(nav, start, goal, observe, steps, DT)
    return outcome, [step[1:4] for step in trace]


def test_the_policy_sees_what_training_shows_it(bounds, room):
    policy = ScriptedPolicy(lambda obs: (0.0, 0.0))
    nav = Navigator(NavConfig(), bounds, RLController(policy, bounds))
    walker = PersonState(1.5, 0.5, math.pi, vx=-0.8, vy=0.1, id="w")
    obs = Observation(0.0, (-1.0, 0.0, 0.3), {"w": walker}, {}, *room)
    assert nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, -2.0, 0.0)), obs) is None
    nav.step(obs)
    seen = policy.observations[-1]
    waypoint = tuple(nav.path.waypoints[nav.wp_index])
    want = ObservationBuilder(policy.env_config.observation, TRAINED_PERSON_RADIUS_M).build(
        (-1.0, 0.0, 0.3), room[0], [(1.5, 0.5, -0.8, 0.1)], waypoint)
    assert seen.keys() == want.keys()
    np.testing.assert_array_equal(seen["grid"], want["grid"])
    np.testing.assert_allclose(seen["goal"], want["goal"])
    assert seen["goal"][0] == pytest.approx(math.dist(waypoint, (-1.0, 0.0)), abs=1e-5)
    assert seen["grid"][1].any() and (seen["grid"][2] < 0).any(), "the walker and its velocity"


def test_a_policy_trained_on_the_final_goal_or_without_velocities_gets_that(bounds, room):
    cfg = EnvConfig(observation=ObservationConfig(goal="final", people_source="perceived",
                                                  velocity_channels=False))
    policy = ScriptedPolicy(lambda obs: (0.0, 0.0), cfg)
    nav = Navigator(NavConfig(), bounds, RLController(policy, bounds))
    walker = PersonState(1.5, 0.5, math.pi, vx=-0.8, id="w")
    obs = Observation(0.0, (-4.0, 0.0, 0.0), {"w": walker}, {}, *room)
    nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(4.0, 0.0, 0.0)), obs)
    nav.step(obs)
    seen = policy.observations[-1]
    assert seen["grid"].shape[0] == 2
    assert seen["goal"][0] == pytest.approx(8.0, abs=1e-5), "the final goal, not a waypoint"


@pytest.mark.parametrize(("asked", "index"), [((5.0, -9.0), (1, -1)), ((-5.0, 9.0), (0, 1))])
def test_the_command_stays_within_the_base_limits(bounds, room, asked, index):
    ctl = RLController(ScriptedPolicy(lambda obs: asked), bounds)
    nav = Navigator(NavConfig(), bounds, ctl)
    obs = Observation(0.0, (0.0, 0.0, 0.0), {}, {}, *room)
    nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)), obs)
    v_lim = (bounds.v_min, bounds.v_max)[index[0]]
    w_lim = index[1] * bounds.omega_max
    inp = ControlInput(0.0, (0.0, 0.0, 0.0), (0.0, 0.0), (3.0, 0.0), (3.0, 0.0, 0.0), True, (),
                       (), frozenset(), frozenset(), *room)
    assert ctl.control(inp) == (v_lim, w_lim)
    for k in range(30):  # and what the Navigator sends, within one step of acceleration each
        cmd = nav.step(Observation(k * DT, (0.0, 0.0, 0.0), {}, {}, *room))
        assert bounds.v_min <= cmd.v <= bounds.v_max and abs(cmd.omega) <= bounds.omega_max


def test_a_decision_holds_for_the_training_period(bounds, room):
    policy = ScriptedPolicy(lambda obs: (0.1, 0.0))
    nav = Navigator(NavConfig(), bounds, RLController(policy, bounds))
    nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)),
              Observation(0.0, (0.0, 0.0, 0.0), {}, {}, *room))
    period = policy.env_config.control.period_s
    for k in range(int(round(4 * period / DT))):
        nav.step(Observation(k * DT, (0.0, 0.0, 0.0), {}, {}, *room))
    assert len(policy.observations) == 4, f"one decision per {period} s"
    nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)),
              Observation(0.45, (0.0, 0.0, 0.0), {}, {}, *room))
    nav.step(Observation(0.45, (0.0, 0.0, 0.0), {}, {}, *room))
    assert len(policy.observations) == 5, "a new goal decides at once"


def test_a_policy_needing_the_range_sensor_is_refused(bounds):
    cfg = EnvConfig(observation=ObservationConfig(obstacles="range_sensor"))
    with pytest.raises(ValueError, match="obstacles 'range_sensor'.*static map only"):
        RLController(ScriptedPolicy(pursuit, cfg), bounds)


def test_the_navigator_with_it_reaches_a_pose_and_turns_to_its_yaw(bounds, room):
    cfg = NavConfig()
    policy = ScriptedPolicy(pursuit)
    nav = Navigator(cfg, bounds, RLController(policy, bounds))
    goal = Goal(Target.POSE, Mode.GO_TO, pose=(2.0, -2.5, math.pi / 2))
    out, poses = run(nav, room, (-1.0, 1.0, 0.0), goal)
    assert out is not None and out.status == Status.SUCCEEDED, out
    x, y, yaw = poses[-1]
    assert math.hypot(x - 2.0, y + 2.5) < cfg.modes.goal_tolerance_m + 0.05
    assert abs(math.remainder(yaw - math.pi / 2, 2 * math.pi)) < cfg.modes.yaw_tolerance_rad + 0.05
    assert len(policy.observations) > 20


def test_the_navigator_with_it_joins_a_person(bounds, room):
    person = PersonState(2.5, 0.0, math.pi, id="t1")
    nav = Navigator(NavConfig(), bounds, RLController(ScriptedPolicy(pursuit), bounds))
    out, poses = run(nav, room, (-1.0, 0.0, 0.0), Goal(Target.PERSON, Mode.JOIN, "t1"),
                     [person])
    assert out is not None and out.status == Status.SUCCEEDED, out
    x, y, yaw = poses[-1]
    assert math.hypot(x - person.x, y - person.y) == pytest.approx(1.1, abs=0.35)
    facing = math.atan2(person.y - y, person.x - x)
    assert abs(math.remainder(facing - yaw, 2 * math.pi)) < 0.2


def test_inside_the_trained_success_radius_it_drives_onto_the_goal_itself(bounds, room):
    """Training episodes end 0.3 m from the goal: a policy that only spins there is not asked."""
    cfg = NavConfig()
    policy = ScriptedPolicy(lambda obs: (0.0, 0.4))
    nav = Navigator(cfg, bounds, RLController(policy, bounds, final_gain_per_s=1.5))
    goal = Goal(Target.POSE, Mode.GO_TO, pose=(1.0, 0.0, math.pi))
    radius = policy.env_config.termination.goal_tolerance_m
    out, poses = run(nav, room, (1.0 - 0.9 * radius, 0.1, -math.pi / 2), goal, steps=100)
    assert out is not None and out.status == Status.SUCCEEDED, out
    assert policy.observations == []
    x, y, yaw = poses[-1]
    assert math.hypot(x - 1.0, y) < cfg.modes.goal_tolerance_m + 0.02
    out, _ = run(nav, room, (1.0 - 3 * radius, 0.0, 0.0), goal, steps=30)
    assert out is None and policy.observations, "outside it, the policy decides"


def test_bad_goals_are_answered_before_the_policy_is_asked(bounds, room):
    policy = ScriptedPolicy(pursuit)
    nav = Navigator(NavConfig(), bounds, RLController(policy, bounds))
    obs = Observation(0.0, (0.0, 0.0, 0.0), {}, {}, *room)
    for goal, text in [
        (Goal(Target.PERSON, Mode.JOIN, "nobody"), "unknown person 'nobody'"),
        (Goal(Target.POSE, Mode.GO_TO, pose=(math.nan, 0.0, 0.0)), "non-finite"),
        (Goal(Target.POSE, Mode.GO_TO, pose=(4.97, 0.0, 0.0)), "inside an obstacle"),
    ]:
        out = nav.start(goal, obs)
        assert out is not None and out.status == Status.INVALID_GOAL and text in out.message
    assert policy.observations == []


def test_the_factory_names_a_bad_policy_parameter(bounds, tmp_path: Path):
    from rl_nav.local_controller import rl_controller

    with pytest.raises(ValueError, match="~policy: 42 is not a path"):
        rl_controller(NavConfig(), bounds, {"policy": 42})
    with pytest.raises(ValueError, match="~policy: cannot load .*missing.zip"):
        rl_controller(NavConfig(), bounds, {"policy": str(tmp_path / "missing.zip")})


def test_a_checkpoint_trained_a_few_steps_drives_within_bounds(bounds, room, tmp_path: Path):
    """A DQN trained 100 steps on a small env, saved with its settings, loaded by the factory."""
    from rl_nav.agents import ALGORITHMS, encoder_policy_kwargs
    from rl_nav.env import SocialNavEnv
    from rl_nav.local_controller import rl_controller
    from rl_nav.policy import write_settings
    from rl_nav.scenarios import ScenarioConfig

    cfg = EnvConfig(observation=ObservationConfig(size_m=3.2, resolution_m=0.2, range_m=1.6))
    env = SocialNavEnv("discrete", cfg, scenario_config=ScenarioConfig(n_people=(0, 1)))
    kwargs = encoder_policy_kwargs("dqn", features_dim=16, cnn_channels=(4, 4),
                                   grid_features_dim=16)
    model = ALGORITHMS["dqn"]("MultiInputPolicy", env, policy_kwargs=kwargs, seed=0,
                              learning_starts=20, buffer_size=200, batch_size=8, device="cpu")
    model.learn(total_timesteps=100)
    model.save(tmp_path / "tiny.zip")
    write_settings(tmp_path / "tiny.yaml", "dqn", "discrete", cfg)
    ctl = rl_controller(NavConfig(), bounds, {"policy": str(tmp_path / "tiny.zip")})
    assert ctl.name == "RL policy dqn (tiny.zip)"
    assert dataclasses.asdict(ctl.policy.env_config) == dataclasses.asdict(cfg)
    ctl.warm_up()
    nav = Navigator(NavConfig(), bounds, ctl)
    obs = Observation(0.0, (0.0, 0.0, 0.0), {}, {}, *room)
    nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)), obs)
    cmd = nav.step(obs)
    assert ctl.last_observation["grid"].shape == (4, 16, 16)
    assert bounds.v_min <= cmd.v <= bounds.v_max and abs(cmd.omega) <= bounds.omega_max
