"""The DQN family's left-right mirror augmentation: the action map, the observation's mirror
image against the observation of the mirrored world, the replay buffer, and train.py with it."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch as th
import yaml
from gymnasium import spaces
from rl_nav.actions import N_DISCRETE_ACTIONS, discrete_actions, mirrored_actions
from rl_nav.agents import D3QN, MirroredDictReplayBuffer
from rl_nav.env import SocialNavEnv
from rl_nav.env_config import ObservationConfig
from rl_nav.evaluation import evaluate_main
from rl_nav.observation import (
    ObservationBuilder,
    lateral_channels,
    mirror_goal,
    mirror_grid,
    mirror_observation,
)
from rl_nav.training import replay_buffer_settings
from social_mpc_nav.grid import Grid
from stable_baselines3.common.buffers import DictReplayBuffer
from test_training import TINY_ENV, run_train


def test_the_action_map_is_an_involution_that_negates_w_and_keeps_v():
    table, mirror = discrete_actions(), mirrored_actions()
    assert mirror.shape == (N_DISCRETE_ACTIONS,)
    assert np.array_equal(mirror[mirror], np.arange(N_DISCRETE_ACTIONS))
    assert np.array_equal(table[mirror, 0], table[:, 0])
    assert np.array_equal(table[mirror, 1], -table[:, 1])
    # index = 7 i_v + i_w: i_w -> 6 - i_w; w = 0 (i_w = 3) maps onto itself
    assert list(mirror[:7]) == [6, 5, 4, 3, 2, 1, 0] and mirror[7 * 3 + 3] == 7 * 3 + 3


def test_lateral_channels_are_the_people_vy_only_with_velocity_channels():
    assert lateral_channels(ObservationConfig()) == (3,)
    assert lateral_channels(ObservationConfig(velocity_channels=False)) == ()


def test_mirroring_a_real_observation_twice_is_the_identity_numpy_and_torch_alike():
    env = SocialNavEnv("discrete")
    obs, _ = env.reset(seed=4)
    for _ in range(3):
        obs, *_ = env.step(7 * 3 + 5)  # forward, turning left
    assert obs["grid"][1].any()  # someone is in view
    mirrored = mirror_observation(obs)
    assert np.array_equal(mirror_observation(mirrored)["grid"], obs["grid"])
    assert np.array_equal(mirror_observation(mirrored)["goal"], obs["goal"])
    assert mirrored["goal"][0] == obs["goal"][0] and mirrored["goal"][1] == -obs["goal"][1]
    # channels 0-2 are reflected row for row, channel 3 (vy) also changes sign
    assert np.array_equal(mirrored["grid"][:3], obs["grid"][:3, ::-1, :])
    assert np.array_equal(mirrored["grid"][3], -obs["grid"][3, ::-1, :])
    as_torch = mirror_observation({k: th.as_tensor(v) for k, v in obs.items()})
    assert np.array_equal(as_torch["grid"].numpy(), mirrored["grid"])
    assert np.array_equal(as_torch["goal"].numpy(), mirrored["goal"])
    assert np.array_equal(obs["grid"], mirror_grid(mirrored["grid"]))  # inputs left unchanged


def test_the_mirror_image_is_the_observation_of_the_mirrored_world():
    """A hand-made map, people (standing and walking) and a goal around the robot at (x0, y0,
    0); the world reflected across its heading line y = y0 gives the mirrored observation,
    every channel exactly. The map's rows are 0.04 m (pooled 5 to a 0.2 m cell, a symmetric
    window) and y0 lies on a row boundary, so the grid's cell centres sample the same map
    cells on both sides."""
    cfg = ObservationConfig()
    builder = ObservationBuilder(cfg, person_radius_m=0.25)
    rng = np.random.default_rng(0)
    res, rows, cols = 0.04, 300, 250                  # 12 m x 10 m
    data = np.zeros((rows, cols), bool)
    data[0, :] = data[-1, :] = data[:, 0] = data[:, -1] = True  # walls
    data[40:70, 60:120] = True                        # a table on one side only
    data[200:215, 150:160] = True
    data |= rng.random((rows, cols)) < 0.002          # clutter
    x0, origin_x, origin_y = 5.01, 0.0, 0.0
    y0 = origin_y + res * rows / 2                    # a row boundary: the mirror line
    mask = Grid(data, origin_x, origin_y, res)
    mirrored_mask = Grid(data[::-1].copy(), origin_x, origin_y, res)
    people = [(6.3, y0 + 1.17, -0.6, 0.3), (4.2, y0 - 0.63, 0.0, 0.0), (7.1, y0 + 0.35, 0.2, -1.0),
              (5.5, y0 - 2.45, 1.1, 0.8)]
    goal = (8.0, y0 + 1.3)
    obs = builder.build((x0, y0, 0.0), mask, people, goal)
    other = ObservationBuilder(cfg, person_radius_m=0.25).build(
        (x0, y0, 0.0), mirrored_mask, [(x, 2 * y0 - y, vx, -vy) for x, y, vx, vy in people],
        (goal[0], 2 * y0 - goal[1]))
    assert obs["grid"][0].any() and obs["grid"][1].sum() > 4 and obs["grid"][3].any()
    assert not np.array_equal(obs["grid"], other["grid"])  # the scene is not symmetric itself
    expected = mirror_observation(obs, lateral_channels(cfg))
    for c in range(4):
        assert np.array_equal(other["grid"][c], expected["grid"][c]), f"channel {c}"
    assert np.array_equal(other["goal"], expected["goal"])
    assert math.isclose(obs["goal"][1], math.atan2(1.3, 3.0 - 0.01), rel_tol=1e-6)


def make_buffer(fraction: float, n: int = 64) -> tuple[MirroredDictReplayBuffer, dict]:
    space = spaces.Dict({"grid": spaces.Box(-1, 1, (4, 6, 6), np.float32),
                         "goal": spaces.Box(-10, 10, (2,), np.float32)})
    buffer = MirroredDictReplayBuffer(n, space, spaces.Discrete(N_DISCRETE_ACTIONS), "cpu",
                                      negate=(3,), fraction=fraction)
    rng = np.random.default_rng(1)
    stored = {"grid": rng.uniform(-1, 1, (n, 4, 6, 6)).astype(np.float32),
              "next": rng.uniform(-1, 1, (n, 4, 6, 6)).astype(np.float32),
              "goal": rng.uniform(-3, 3, (n, 2)).astype(np.float32),
              "action": rng.integers(0, N_DISCRETE_ACTIONS, n)}
    stored["goal"][:, 0] = np.arange(n)  # the distance names the transition
    for i in range(n):
        buffer.add({"grid": stored["grid"][i:i + 1], "goal": stored["goal"][i:i + 1]},
                   {"grid": stored["next"][i:i + 1], "goal": stored["goal"][i:i + 1] + 1},
                   stored["action"][i:i + 1], np.array([float(i)]), np.array([0.0]), [{}])
    return buffer, stored


@pytest.mark.parametrize("fraction", [0.0, 0.5, 1.0])
def test_the_buffer_mirrors_that_fraction_of_each_batch_and_nothing_else(fraction):
    buffer, stored = make_buffer(fraction)
    np.random.seed(0)
    batch = buffer.sample(32)
    mirror = mirrored_actions()
    flipped = 0
    for k in range(32):
        i = int(batch.observations["goal"][k, 0])
        grid = batch.observations["grid"][k].numpy()
        nxt = batch.next_observations["grid"][k].numpy()
        angle, action = float(batch.observations["goal"][k, 1]), int(batch.actions[k, 0])
        assert float(batch.rewards[k, 0]) == i  # reward kept
        if np.array_equal(grid, stored["grid"][i]):
            assert np.array_equal(nxt, stored["next"][i]) and action == stored["action"][i]
            assert angle == stored["goal"][i, 1]
        else:
            flipped += 1
            assert np.array_equal(grid, mirror_grid(stored["grid"][i]))
            assert np.array_equal(nxt, mirror_grid(stored["next"][i]))
            assert angle == -stored["goal"][i, 1] and action == mirror[stored["action"][i]]
            assert float(batch.next_observations["goal"][k, 1]) == -(stored["goal"][i, 1] + 1)
    assert flipped == round(32 * fraction)
    # the stored transitions themselves are never changed
    assert np.array_equal(buffer.observations["grid"][:, 0], stored["grid"])
    assert np.array_equal(buffer.actions[:, 0, 0], stored["action"])


def test_the_buffer_needs_the_28_actions():
    space = spaces.Dict({"grid": spaces.Box(-1, 1, (4, 6, 6), np.float32),
                         "goal": spaces.Box(-10, 10, (2,), np.float32)})
    with pytest.raises(ValueError, match="28 discrete"):
        MirroredDictReplayBuffer(8, space, spaces.Box(-1, 1, (2,)), "cpu")
    assert mirror_goal(np.array([2.0, 0.5]))[1] == -0.5


def test_the_mirror_setting_picks_the_buffer_per_algorithm():
    env = SocialNavEnv("discrete").cfg
    mirrored = replay_buffer_settings("d3qn", True, env)["replay_buffer_class"]
    assert mirrored is MirroredDictReplayBuffer
    assert replay_buffer_settings("dqn", True, env)["replay_buffer_kwargs"] == {"negate": (3,)}
    assert replay_buffer_settings("ddqn", False, env) == {"replay_buffer_class": None,
                                                           "replay_buffer_kwargs": {}}
    assert replay_buffer_settings("sac", False, env) == {}
    with pytest.raises(ValueError, match="only the DQN family"):
        replay_buffer_settings("sac", True, env)
    with pytest.raises(ValueError, match="true or false"):
        replay_buffer_settings("d3qn", "yes", env)


def test_train_d3qn_with_mirroring_writes_a_checkpoint_that_evaluate_loads(tmp_path, capsys):
    env_yaml = tmp_path / "env.yaml"
    env_yaml.write_text(yaml.safe_dump(TINY_ENV))
    assert run_train(tmp_path, env_yaml, "d3qn", 300) == 0
    settings = yaml.safe_load((tmp_path / "policy.yaml").read_text())
    assert settings["hyperparameters"]["mirror"] is True  # train.yaml's default
    model = D3QN.load(tmp_path / "policy.zip", device="cpu")
    assert model.replay_buffer_class is MirroredDictReplayBuffer
    assert model._n_updates > 0  # it learnt from mirrored batches
    assert evaluate_main([str(tmp_path / "policy.zip"), "--episodes", "1",
                          "--out", str(tmp_path)]) == 0
    assert "success rate" in capsys.readouterr().out
    off = tmp_path / "off"
    assert run_train(off, env_yaml, "d3qn", 40, "--set", "mirror=false") == 0
    assert yaml.safe_load((off / "policy.yaml").read_text())["hyperparameters"]["mirror"] is False
    assert D3QN.load(off / "policy.zip", device="cpu").replay_buffer_class in (None,
                                                                               DictReplayBuffer)
    # a resume follows the setting given now, whatever the checkpoint had
    plain = tmp_path / "plain"
    assert run_train(plain, env_yaml, "d3qn", 40, "--set", "mirror=false",
                     "--resume", str(tmp_path / "policy.zip")) == 0
    assert D3QN.load(plain / "policy.zip", device="cpu").replay_buffer_class in (
        None, DictReplayBuffer)
    again = tmp_path / "again"
    assert run_train(again, env_yaml, "d3qn", 40, "--resume", str(off / "policy.zip")) == 0
    assert D3QN.load(again / "policy.zip", device="cpu").replay_buffer_class is (
        MirroredDictReplayBuffer)
    assert run_train(tmp_path / "sac", env_yaml, "sac", 40, "--set", "mirror=true") == 2
    assert "only the DQN family" in capsys.readouterr().err
