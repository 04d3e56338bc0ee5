"""The navigation encoder: one features extractor for every RL agent's actor and critic.

The observation is a ``spaces.Dict``:

* ``"grid"``: float32 (C, H, W), robot-centric, one channel per layer (static obstacles, people,
  optionally people's velocities); values in [0, 1] or [-1, 1], so nothing is rescaled here;
* ``"goal"``: float32 (distance_m, angle_rad) of the goal in the robot frame.

The grid goes through a small strided CNN; the goal through a layer of radial basis functions in
polar coordinates whose centres and widths are learnt, so that the agent can spend its resolution
where it matters (near goals, goals straight ahead) instead of on a fixed tiling. Both are
concatenated and mapped linearly (then ReLU, as SB3's own extractors do) to ``features_dim``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch as th
from gymnasium import spaces
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn


class GoalRBF(nn.Module):
    """Gaussian radial basis functions over a goal given as (distance_m, angle_rad).

    Centre k has a distance ``mu_k``, a direction ``nu_k`` and its own widths ``sigma_d,k`` and
    ``sigma_a,k`` (all learnt; widths through their logarithm so they stay positive)::

        phi_k = exp(-(d - mu_k)^2 / (2 sigma_d,k^2) - 2 (1 - cos(a - nu_k)) / (2 sigma_a,k^2))

    ``2 (1 - cos(a - nu))`` is the squared chord between the unit vectors (cos a, sin a) and
    (cos nu, sin nu): about ``(a - nu)^2`` for small differences, periodic in the angle and smooth
    everywhere, so a goal at pi - eps and one at -pi + eps (both right behind) look the same.

    The distance is clamped to ``max_distance_m`` first: beyond the local grid a goal is just
    "far", and the last ring of centres keeps it from vanishing into all-zero features.
    Initially the centres tile ``n_distance`` rings from 0 to ``max_distance_m`` times
    ``n_angle`` evenly spaced directions, each as wide as the spacing of its tiling.
    """

    def __init__(self, n_distance: int = 4, n_angle: int = 8, max_distance_m: float = 5.0) -> None:
        super().__init__()
        if n_distance < 1 or n_angle < 1:
            raise ValueError(f"need >= 1 ring and >= 1 direction, got {n_distance}, {n_angle}")
        if not max_distance_m > 0:
            raise ValueError(f"max_distance_m must be > 0, got {max_distance_m}")
        self.max_distance_m = float(max_distance_m)
        rings = th.linspace(0.0, self.max_distance_m, n_distance)
        directions = -math.pi + 2.0 * math.pi * th.arange(n_angle, dtype=th.float32) / n_angle
        mu, nu = th.meshgrid(rings, directions, indexing="ij")
        ring_spacing = self.max_distance_m / max(n_distance - 1, 1)
        direction_spacing = 2.0 * math.pi / n_angle
        self.centre_distance = nn.Parameter(mu.reshape(-1).clone())
        self.centre_angle = nn.Parameter(nu.reshape(-1).clone())
        self.log_sigma_distance = nn.Parameter(th.full((mu.numel(),), math.log(ring_spacing)))
        self.log_sigma_angle = nn.Parameter(th.full((mu.numel(),), math.log(direction_spacing)))

    @property
    def n_centres(self) -> int:
        return self.centre_distance.numel()

    def forward(self, goal: th.Tensor) -> th.Tensor:
        """(B, 2) goals -> (B, n_centres) activations in (0, 1]."""
        distance = goal[:, :1].clamp(0.0, self.max_distance_m)
        angle = goal[:, 1:2]
        d2 = (distance - self.centre_distance) ** 2
        chord2 = 2.0 * (1.0 - th.cos(angle - self.centre_angle))
        sigma_d2 = th.exp(2.0 * self.log_sigma_distance)
        sigma_a2 = th.exp(2.0 * self.log_sigma_angle)
        return th.exp(-d2 / (2.0 * sigma_d2) - chord2 / (2.0 * sigma_a2))


def grid_cnn(in_channels: int, channels: Sequence[int]) -> nn.Sequential:
    """Conv layers, each halving the resolution (stride 2): 5x5 first, then 3x3; then flatten."""
    layers: list[nn.Module] = []
    previous = in_channels
    for i, out in enumerate(channels):
        kernel = 5 if i == 0 else 3
        layers += [nn.Conv2d(previous, out, kernel, stride=2, padding=kernel // 2), nn.ReLU()]
        previous = out
    layers.append(nn.Flatten())
    return nn.Sequential(*layers)


class NavigationEncoder(BaseFeaturesExtractor):
    """CNN over the grid + learnable polar RBFs over the goal -> ``features_dim`` features.

    Use it with SB3's ``MultiInputPolicy``::

        policy_kwargs=dict(features_extractor_class=NavigationEncoder,
                           features_extractor_kwargs=dict(features_dim=128))

    :param observation_space: a ``spaces.Dict`` with ``grid_key`` (C, H, W) and ``goal_key`` (2,)
    :param features_dim: size of the output (default 128)
    :param cnn_channels: output channels of the conv layers (default (16, 32, 32): a 64x64 grid
        becomes 32x8x8)
    :param grid_features_dim: size of the linear layer after the CNN's flatten (default 128)
    :param n_distance_centres: rings of RBF centres (default 4)
    :param n_angle_centres: directions of RBF centres (default 8; 4 x 8 = 32 centres)
    :param max_goal_distance_m: the farthest ring, and the clamp of the goal distance (default 5 m)
    """

    def __init__(
        self,
        observation_space: spaces.Dict,
        features_dim: int = 128,
        cnn_channels: Sequence[int] = (16, 32, 32),
        grid_features_dim: int = 128,
        n_distance_centres: int = 4,
        n_angle_centres: int = 8,
        max_goal_distance_m: float = 5.0,
        grid_key: str = "grid",
        goal_key: str = "goal",
    ) -> None:
        super().__init__(observation_space, features_dim)
        grid_space, _ = _check_space(observation_space, grid_key, goal_key)
        self.grid_key, self.goal_key = grid_key, goal_key
        self.cnn = grid_cnn(grid_space.shape[0], tuple(cnn_channels))
        with th.no_grad():  # the flattened size, from one forward pass (as SB3's NatureCNN)
            n_flat = self.cnn(th.zeros(1, *grid_space.shape)).shape[1]
        self.grid_linear = nn.Sequential(nn.Linear(n_flat, grid_features_dim), nn.ReLU())
        self.goal_rbf = GoalRBF(n_distance_centres, n_angle_centres, max_goal_distance_m)
        self.head = nn.Sequential(
            nn.Linear(grid_features_dim + self.goal_rbf.n_centres, features_dim), nn.ReLU()
        )

    def forward(self, observations: dict[str, th.Tensor]) -> th.Tensor:
        grid = self.grid_linear(self.cnn(observations[self.grid_key]))
        goal = self.goal_rbf(observations[self.goal_key])
        return self.head(th.cat([grid, goal], dim=1))


def _check_space(
    space: spaces.Space, grid_key: str, goal_key: str
) -> tuple[spaces.Box, spaces.Box]:
    """The grid and goal boxes, or a ValueError saying what the observation space lacks."""
    if not isinstance(space, spaces.Dict):
        raise ValueError(f"NavigationEncoder needs a spaces.Dict observation, got {space}")
    for key in (grid_key, goal_key):
        if not isinstance(space.spaces.get(key), spaces.Box):
            raise ValueError(f"observation space lacks a Box {key!r}: {space}")
    grid, goal = space[grid_key], space[goal_key]
    if len(grid.shape) != 3:
        raise ValueError(f"{grid_key!r} must be (C, H, W), got shape {grid.shape}")
    if goal.shape != (2,):
        raise ValueError(f"{goal_key!r} must be (distance_m, angle_rad), got shape {goal.shape}")
    return grid, goal
