"""The navigation encoder: shapes, learnable RBFs, the angle's wrap-around, and every algorithm.

``TinyNavEnv`` is a toy: a random 3x16x16 grid (ignored by its dynamics) and a goal that the
robot approaches by integrating (v, w); it only has to give the algorithms dict observations.
"""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from rl_nav.actions import (
    N_DISCRETE_ACTIONS,
    continuous_to_velocity,
    discrete_to_velocity,
)
from rl_nav.agents import ALGORITHMS, DuelingHead, encoder_policy_kwargs
from rl_nav.encoder import GoalRBF, NavigationEncoder

SMALL = dict(features_dim=32, cnn_channels=(8, 16), grid_features_dim=32, n_distance_centres=3,
             n_angle_centres=4, max_goal_distance_m=4.0)
LIMITS = dict(v_min=0.0, v_max=0.5, w_max=0.5)  # the test's own base, not ARI's


def nav_space(channels: int = 3, height: int = 16, width: int = 16) -> spaces.Dict:
    return spaces.Dict({
        "grid": spaces.Box(-1.0, 1.0, (channels, height, width), np.float32),
        "goal": spaces.Box(np.array([0.0, -math.pi], np.float32),
                           np.array([20.0, math.pi], np.float32)),
    })


class TinyNavEnv(gym.Env):
    """Drive to a goal 1-4 m away; reward: progress in m; ends within 0.3 m or after 25 steps."""

    def __init__(self, continuous: bool) -> None:
        self.observation_space = nav_space()
        self.continuous = continuous
        self.action_space = (spaces.Box(-1.0, 1.0, (2,), np.float32) if continuous
                             else spaces.Discrete(N_DISCRETE_ACTIONS))
        self._goal_xy = np.zeros(2)
        self._steps = 0

    def _obs(self) -> dict[str, np.ndarray]:
        grid = self.np_random.uniform(-1.0, 1.0, (3, 16, 16)).astype(np.float32)
        grid[:2] = (grid[:2] > 0.8).astype(np.float32)  # obstacles, people: occupancy
        d = float(np.hypot(*self._goal_xy))
        a = math.atan2(self._goal_xy[1], self._goal_xy[0])
        return {"grid": grid, "goal": np.array([min(d, 20.0), a], np.float32)}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        d, a = self.np_random.uniform(1.0, 4.0), self.np_random.uniform(-math.pi, math.pi)
        self._goal_xy = d * np.array([math.cos(a), math.sin(a)])
        self._steps = 0
        return self._obs(), {}

    def step(self, action):
        if self.continuous:
            v, w = continuous_to_velocity(action, **LIMITS)
        else:
            v, w = discrete_to_velocity(int(action))
        before, dt = float(np.hypot(*self._goal_xy)), 0.5
        # the goal in the robot frame after moving v*dt forward and turning w*dt
        x, y = self._goal_xy - np.array([v * dt, 0.0])
        c, s = math.cos(-w * dt), math.sin(-w * dt)
        self._goal_xy = np.array([c * x - s * y, s * x + c * y])
        self._steps += 1
        after = float(np.hypot(*self._goal_xy))
        return self._obs(), before - after, after < 0.3, self._steps >= 25, {}


def goals(*pairs: tuple[float, float]) -> th.Tensor:
    return th.tensor(pairs, dtype=th.float32)


def observation(space: spaces.Dict, goal: th.Tensor, seed: int = 0) -> dict[str, th.Tensor]:
    """One random grid (the same for every goal) and the goals."""
    grid = th.rand(1, *space["grid"].shape, generator=th.Generator().manual_seed(seed))
    return {"grid": grid.expand(goal.shape[0], -1, -1, -1), "goal": goal}


@pytest.mark.parametrize("shape", [(3, 16, 16), (2, 20, 12), (4, 64, 64)])
def test_output_shape(shape: tuple[int, int, int]) -> None:
    space = nav_space(*shape)
    encoder = NavigationEncoder(space, features_dim=48)
    out = encoder(observation(space, goals((1.0, 0.3), (2.5, -2.0), (0.0, 3.1))))
    assert encoder.features_dim == 48
    assert out.shape == (3, 48)
    assert th.isfinite(out).all()


def test_defaults() -> None:
    encoder = NavigationEncoder(nav_space(3, 64, 64))
    assert encoder.features_dim == 128
    assert encoder.goal_rbf.n_centres == 32
    assert encoder.grid_linear[0].in_features == 32 * 8 * 8  # three stride-2 convs: 64 -> 8


def test_gradients_reach_rbf_centres_and_widths() -> None:
    th.manual_seed(0)
    space = nav_space()
    encoder = NavigationEncoder(space, **SMALL)
    rbf = encoder.goal_rbf
    params = [rbf.centre_distance, rbf.centre_angle, rbf.log_sigma_distance, rbf.log_sigma_angle]
    assert all(p.requires_grad for p in params)
    assert {id(p) for p in params} <= {id(p) for p in encoder.parameters()}  # the optimiser's
    batch = goals(*[(d, a) for d in (0.5, 1.5, 3.0) for a in (-2.5, -0.7, 0.4, 2.0)])
    encoder(observation(space, batch)).square().sum().backward()
    for p in params:
        assert p.grad is not None and p.grad.abs().sum() > 0


def test_rbf_activations() -> None:
    rbf = GoalRBF(n_distance=3, n_angle=4, max_distance_m=4.0).requires_grad_(False)
    phi = rbf(goals((0.0, -math.pi), (2.0, 0.0), (3.3, 1.0)))
    assert phi.shape == (3, 12)
    assert ((phi > 0) & (phi <= 1)).all()
    # a goal on a centre activates it fully: centre 0 is (0 m, -pi), centre 6 is (2 m, 0)
    assert phi[0, 0].item() == pytest.approx(1.0)
    assert phi[1, 6].item() == pytest.approx(1.0)
    # beyond the last ring a goal is "far": the distance is clamped
    th.testing.assert_close(rbf(goals((50.0, 1.0))), rbf(goals((4.0, 1.0))))


def test_angle_wraps_around() -> None:
    eps = 1e-4
    rbf = GoalRBF(n_distance=3, n_angle=5, max_distance_m=4.0)  # no centre right behind
    behind = rbf(goals((2.0, math.pi - eps), (2.0, -math.pi + eps)))
    th.testing.assert_close(behind[0], behind[1], atol=1e-3, rtol=0)
    ahead = rbf(goals((2.0, 0.0)))
    assert (behind[0] - ahead[0]).abs().max() > 0.1  # features do depend on the angle
    space = nav_space()
    encoder = NavigationEncoder(space, **SMALL)
    with th.no_grad():
        out = encoder(observation(space, goals((2.0, math.pi - eps), (2.0, -math.pi + eps))))
    th.testing.assert_close(out[0], out[1], atol=1e-3, rtol=0)


def test_rejects_observation_spaces_it_cannot_read() -> None:
    box = spaces.Box(0.0, 1.0, (3, 16, 16), np.float32)
    with pytest.raises(ValueError):
        NavigationEncoder(box)
    with pytest.raises(ValueError):
        NavigationEncoder(spaces.Dict({"grid": box}))
    with pytest.raises(ValueError):
        NavigationEncoder(spaces.Dict({"grid": spaces.Box(0, 1, (16, 16)), "goal": box}))


# (algorithm, continuous actions?, algorithm arguments); ~100 steps each, a second or two.
OFF_POLICY = dict(learning_starts=16, batch_size=16, buffer_size=500, train_freq=1)
RUNS = [
    ("dqn", False, dict(OFF_POLICY, target_update_interval=20)),
    ("ddqn", False, dict(OFF_POLICY, target_update_interval=20)),
    ("d3qn", False, dict(OFF_POLICY, target_update_interval=20)),
    ("a2c", False, dict(n_steps=8)),
    ("a2c", True, dict(n_steps=8)),
    ("sac", True, OFF_POLICY),
    ("td3", True, OFF_POLICY),
    ("ddpg", True, OFF_POLICY),
]


@pytest.mark.parametrize(("name", "continuous", "kwargs"), RUNS,
                         ids=[f"{n}-{'box' if c else 'discrete'}" for n, c, _ in RUNS])
def test_trains_saves_and_loads_in_every_algorithm(name: str, continuous: bool, kwargs: dict,
                                                   tmp_path: Path) -> None:
    algo = ALGORITHMS[name]
    policy_kwargs = dict(encoder_policy_kwargs(name, **SMALL), net_arch=[32])
    model = algo("MultiInputPolicy", TinyNavEnv(continuous), policy_kwargs=policy_kwargs, seed=0,
                 device="cpu", **kwargs)
    encoders = [m for m in model.policy.modules() if isinstance(m, NavigationEncoder)]
    assert encoders
    if name in ("sac", "td3", "ddpg"):  # one encoder for actor and critic
        assert model.policy.critic.features_extractor is model.policy.actor.features_extractor
    if name == "a2c":
        assert model.policy.share_features_extractor
    trained = encoders[0]  # DQN family: the online net's; actor-critic: the (shared) actor's
    before = {n: p.detach().clone() for n, p in trained.named_parameters()}

    model.learn(total_timesteps=96)

    after = dict(trained.named_parameters())
    changed = {n for n in before if not th.equal(before[n], after[n])}
    learnt = {"cnn.0.weight", "grid_linear.0.weight", "head.0.weight", "goal_rbf.centre_distance",
              "goal_rbf.centre_angle", "goal_rbf.log_sigma_distance", "goal_rbf.log_sigma_angle"}
    assert learnt <= changed, f"not trained: {sorted(learnt - changed)}"
    if name == "d3qn":
        assert isinstance(model.q_net.q_net, DuelingHead)

    env = TinyNavEnv(continuous)
    obs, _ = env.reset(seed=1)
    action, _ = model.predict(obs, deterministic=True)
    assert env.action_space.contains(action if continuous else int(action))
    model.save(tmp_path / name)
    loaded = algo.load(tmp_path / f"{name}.zip", device="cpu")
    assert type(loaded.policy) is type(model.policy)
    np.testing.assert_allclose(loaded.predict(obs, deterministic=True)[0], action, atol=1e-6)
