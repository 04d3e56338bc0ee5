"""DDQN's target and the dueling head, on hand-set weights and a hand-made replay buffer.

The networks are a single linear layer over a 2-d observation (FlattenExtractor, net_arch=[]),
so Q(s) = W s + b and every expected number is computed here from W and b.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from rl_nav.agents import (
    ALGORITHMS,
    D3QN,
    DDQN,
    DuelingDQNPolicy,
    DuelingHead,
    DuelingMultiInputPolicy,
    DuelingQNetwork,
    action_kind,
    encoder_policy_kwargs,
    is_discrete,
)
from rl_nav.encoder import NavigationEncoder
from stable_baselines3 import A2C, DQN, SAC
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.torch_layers import FlattenExtractor
from stable_baselines3.dqn.policies import QNetwork

GAMMA = 0.9
S = np.array([1.0, 0.0], dtype=np.float32)  # Q(s) is W's first column
S_NEXT = np.array([0.0, 1.0], dtype=np.float32)  # Q(s') is W's second column
ACTION, REWARD = 0, 1.0
# Online net: Q(s) = [2, 0, 0], Q(s') = [1, 3, 2] -> online argmax at s' is action 1.
W_ONLINE = np.array([[2.0, 1.0], [0.0, 3.0], [0.0, 2.0]], dtype=np.float32)
# Target net: Q(s') = [5, 0.5, 1] -> its max (5, action 0) is not its value at action 1 (0.5).
W_TARGET = np.array([[0.0, 5.0], [0.0, 0.5], [0.0, 1.0]], dtype=np.float32)


class _BoxEnv(gym.Env):
    """Just the spaces for the algorithm's constructor; nothing is collected from it."""

    observation_space = spaces.Box(-10.0, 10.0, (2,), np.float32)
    action_space = spaces.Discrete(3)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return np.zeros(2, np.float32), {}

    def step(self, action):
        return np.zeros(2, np.float32), 0.0, True, False, {}


def huber(x: float) -> float:
    return 0.5 * x * x if abs(x) < 1.0 else abs(x) - 0.5


def q_values(weights: np.ndarray, obs: np.ndarray, dueling: bool) -> np.ndarray:
    """The hand-set networks' Q: W s (plain), or 0 + A - mean(A) with A = W s (dueling, V = 0)."""
    q = weights @ obs
    return q - q.mean() if dueling else q


def set_linear(layer: th.nn.Linear, weight: np.ndarray) -> None:
    with th.no_grad():
        layer.weight.copy_(th.as_tensor(weight))
        layer.bias.zero_()


def model_with_hand_made_buffer(algo: type[DQN], done: bool) -> DQN:
    model = algo("MlpPolicy", _BoxEnv(), policy_kwargs=dict(net_arch=[]), gamma=GAMMA,
                 learning_starts=0, batch_size=4, buffer_size=8, seed=0, device="cpu")
    model.set_logger(Logger(folder=None, output_formats=[]))
    for net, weight in ((model.q_net, W_ONLINE), (model.q_net_target, W_TARGET)):
        if isinstance(net.q_net, DuelingHead):
            set_linear(net.q_net.value_net[0], np.zeros((1, 2), np.float32))
            set_linear(net.q_net.advantage_net[0], weight)
        else:
            set_linear(net.q_net[0], weight)
    # One transition: every sampled batch is 4 copies of it, so the loss is its own.
    model.replay_buffer.add(S[None], S_NEXT[None], np.array([ACTION]), np.array([REWARD]),
                            np.array([done]), [{}])
    return model


def expected_loss(double: bool, dueling: bool, done: bool) -> float:
    q_next_target = q_values(W_TARGET, S_NEXT, dueling)
    if double:
        next_value = q_next_target[np.argmax(q_values(W_ONLINE, S_NEXT, dueling))]
    else:
        next_value = q_next_target.max()
    target = REWARD + (0.0 if done else GAMMA * next_value)
    return huber(q_values(W_ONLINE, S, dueling)[ACTION] - target)


def one_train_step_loss(model: DQN) -> float:
    model.train(gradient_steps=1, batch_size=4)
    return model.logger.name_to_value["train/loss"]


def test_the_hand_made_case_separates_dqn_from_double_dqn() -> None:
    assert expected_loss(double=False, dueling=False, done=False) == pytest.approx(3.0)  # 2 - 5.5
    assert expected_loss(double=True, dueling=False, done=False) == pytest.approx(huber(0.55))


def test_ddqn_loss_is_the_double_dqn_value_and_dqn_is_not() -> None:
    ddqn_loss = one_train_step_loss(model_with_hand_made_buffer(DDQN, done=False))
    dqn_loss = one_train_step_loss(model_with_hand_made_buffer(DQN, done=False))
    assert ddqn_loss == pytest.approx(expected_loss(double=True, dueling=False, done=False))
    assert dqn_loss == pytest.approx(expected_loss(double=False, dueling=False, done=False))
    assert ddqn_loss != pytest.approx(dqn_loss)  # SB3's DQN fails the Double DQN expectation


def test_ddqn_next_value_is_target_net_at_online_argmax() -> None:
    model = model_with_hand_made_buffer(DDQN, done=False)
    next_obs = th.as_tensor(np.stack([S_NEXT, S]))  # at s: online argmax 0, target value 0
    with th.no_grad():
        values = model.double_q_next_values(next_obs)
    assert values.shape == (2, 1)
    np.testing.assert_allclose(values.numpy(), [[0.5], [0.0]])


def test_terminal_transition_has_no_bootstrap() -> None:
    # With done=1 both targets are the reward: the two algorithms agree.
    for algo in (DQN, DDQN):
        loss = one_train_step_loss(model_with_hand_made_buffer(algo, done=True))
        assert loss == pytest.approx(huber(2.0 - REWARD))


def test_d3qn_is_double_and_dueling() -> None:
    model = model_with_hand_made_buffer(D3QN, done=False)
    assert isinstance(model.policy, DuelingDQNPolicy)
    assert isinstance(model.q_net, DuelingQNetwork) and isinstance(model.q_net_target,
                                                                    DuelingQNetwork)
    loss = one_train_step_loss(model)
    assert loss == pytest.approx(expected_loss(double=True, dueling=True, done=False))
    assert loss != pytest.approx(expected_loss(double=False, dueling=True, done=False))


def test_ddqn_train_steps_the_online_net_only() -> None:
    model = model_with_hand_made_buffer(DDQN, done=False)
    one_train_step_loss(model)
    assert model._n_updates == 1
    assert not np.allclose(model.q_net.q_net[0].weight.detach().numpy(), W_ONLINE)
    np.testing.assert_array_equal(model.q_net_target.q_net[0].weight.detach().numpy(), W_TARGET)


def dueling_network() -> DuelingQNetwork:
    space = spaces.Box(-10.0, 10.0, (2,), np.float32)
    return DuelingQNetwork(space, spaces.Discrete(3), FlattenExtractor(space), features_dim=2,
                           net_arch=[])


def test_dueling_q_is_value_plus_centred_advantages() -> None:
    net = dueling_network()
    wv, bv = np.array([[0.5, -1.0]]), np.array([0.25])
    wa, ba = np.array([[1.0, 2.0], [3.0, -1.0], [0.0, 4.0]]), np.array([0.1, -0.2, 0.3])
    with th.no_grad():
        net.q_net.value_net[0].weight.copy_(th.as_tensor(wv))
        net.q_net.value_net[0].bias.copy_(th.as_tensor(bv))
        net.q_net.advantage_net[0].weight.copy_(th.as_tensor(wa))
        net.q_net.advantage_net[0].bias.copy_(th.as_tensor(ba))
    obs = np.array([[1.0, 2.0], [-1.0, 0.5]], dtype=np.float32)
    value = obs @ wv.T + bv
    adv = obs @ wa.T + ba
    expected = value + adv - adv.mean(axis=1, keepdims=True)
    with th.no_grad():
        q = net(th.as_tensor(obs)).numpy()
        np.testing.assert_allclose(q, expected, rtol=0, atol=1e-6)
        np.testing.assert_array_equal(net._predict(th.as_tensor(obs)).numpy(), adv.argmax(axis=1))
        # A constant added to every advantage leaves Q unchanged ...
        net.q_net.advantage_net[0].bias.add_(7.0)
        np.testing.assert_allclose(net(th.as_tensor(obs)).numpy(), expected, rtol=0, atol=1e-5)


def test_plain_q_network_fails_the_dueling_identity() -> None:
    space = spaces.Box(-10.0, 10.0, (2,), np.float32)
    net = QNetwork(space, spaces.Discrete(3), FlattenExtractor(space), features_dim=2, net_arch=[])
    obs = th.ones(1, 2)
    with th.no_grad():
        before = net(obs).clone()
        net.q_net[0].bias.add_(7.0)  # ... whereas a plain Q-network's values move with it
        assert not th.allclose(net(obs), before)


def test_registry_and_action_kinds() -> None:
    assert set(ALGORITHMS) == {"dqn", "ddqn", "d3qn", "ddpg", "td3", "a2c", "sac", "ppo"}
    assert ALGORITHMS["ddqn"] is DDQN and ALGORITHMS["d3qn"] is D3QN and ALGORITHMS["sac"] is SAC
    assert [n for n in ALGORITHMS if is_discrete(n)] == ["dqn", "ddqn", "d3qn", "a2c", "ppo"]
    assert {action_kind(n) for n in ("ddpg", "td3", "sac")} == {"continuous"}
    assert action_kind("D3QN") == "discrete"
    with pytest.raises(ValueError):
        action_kind("trpo")


def test_encoder_policy_kwargs() -> None:
    dqn = encoder_policy_kwargs("d3qn", features_dim=64)
    assert dqn == dict(features_extractor_class=NavigationEncoder,
                       features_extractor_kwargs=dict(features_dim=64))
    assert encoder_policy_kwargs("sac")["share_features_extractor"] is True
    assert encoder_policy_kwargs("a2c", share_features_extractor=False)[
        "share_features_extractor"] is False
    assert D3QN.policy_aliases["MultiInputPolicy"] is DuelingMultiInputPolicy
    assert A2C is ALGORITHMS["a2c"]
