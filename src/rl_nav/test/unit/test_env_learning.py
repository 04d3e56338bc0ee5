"""Smoke test: SB3's DQN (from rl_nav.agents) with the NavigationEncoder learns on the env."""

from __future__ import annotations

import numpy as np
import torch as th
from rl_nav.agents import ALGORITHMS, encoder_policy_kwargs
from rl_nav.env import SocialNavEnv, shipped_robot
from rl_nav.env_config import EnvConfig, ObservationConfig
from rl_nav.scenarios import ScenarioConfig

TINY = EnvConfig(observation=ObservationConfig(size_m=3.2, resolution_m=0.2, range_m=1.6))


def test_dqn_learns_100_steps_on_the_env():
    env = SocialNavEnv("discrete", TINY, scenario_config=ScenarioConfig(n_people=(1, 3)),
                       robot=shipped_robot())
    kwargs = encoder_policy_kwargs("dqn", features_dim=32, cnn_channels=(8, 8),
                                   grid_features_dim=32)
    model = ALGORITHMS["dqn"]("MultiInputPolicy", env, policy_kwargs=kwargs, seed=0,
                              learning_starts=20, buffer_size=200, batch_size=16,
                              train_freq=4, target_update_interval=20, device="cpu")
    before = [p.detach().clone() for p in model.policy.q_net.features_extractor.parameters()]
    model.learn(total_timesteps=100)
    after = list(model.policy.q_net.features_extractor.parameters())
    assert any(not th.equal(a, b) for a, b in zip(after, before, strict=True))
    obs, _ = env.reset(seed=1)
    action, _ = model.predict(obs, deterministic=True)
    assert env.action_space.contains(int(np.asarray(action)))
