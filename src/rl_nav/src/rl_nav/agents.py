"""The RL agents: SB3's algorithms plus Double DQN and dueling Double DQN (D3QN).

Neither DDQN nor D3QN is in stable-baselines3 or sb3-contrib, so both are built on SB3's DQN,
changing only what differs:

* ``DDQN`` values the next state with the target network at the action that the *online*
  network prefers (van Hasselt et al. 2016), which curbs DQN's overestimation from taking a max
  over noisy estimates; everything else in ``train()`` is SB3 2.9's DQN.train.
* ``D3QN`` is DDQN with a dueling Q-network, Q = V + A - mean(A) (Wang et al. 2016), by default.

``MirroredDictReplayBuffer`` (the DQN family's ``mirror`` option in train.yaml) replays a random
half of each sampled batch as its left-right mirror image: navigation among people has no
preferred side, so Q(s, a) = Q(mirror(s), mirror(a)).
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3 import A2C, DDPG, DQN, PPO, SAC, TD3
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.buffers import DictReplayBuffer
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, create_mlp
from stable_baselines3.common.type_aliases import DictReplayBufferSamples, PyTorchObs
from stable_baselines3.dqn.policies import CnnPolicy, DQNPolicy, MultiInputPolicy, QNetwork
from torch import nn
from torch.nn import functional as F

from rl_nav.actions import N_DISCRETE_ACTIONS, mirrored_actions
from rl_nav.encoder import NavigationEncoder
from rl_nav.observation import mirror_goal, mirror_grid


class DDQN(DQN):
    """Double DQN: target r + gamma * Q_target(s', argmax_a Q_online(s', a)) instead of max_a."""

    def train(self, gradient_steps: int, batch_size: int = 100) -> None:
        # SB3 2.9's DQN.train, line for line, except for the next-state value.
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)

        losses = []
        for _ in range(gradient_steps):
            replay_data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)  # type: ignore[union-attr]
            # For n-step replay, discount factor is gamma**n_steps (when no early termination)
            discounts = replay_data.discounts if replay_data.discounts is not None else self.gamma

            with th.no_grad():
                next_q_values = self.double_q_next_values(replay_data.next_observations)
                target_q_values = (
                    replay_data.rewards + (1 - replay_data.dones) * discounts * next_q_values
                )

            current_q_values = self.q_net(replay_data.observations)
            current_q_values = th.gather(current_q_values, dim=1, index=replay_data.actions.long())

            loss = F.smooth_l1_loss(current_q_values, target_q_values)
            losses.append(loss.item())

            self.policy.optimizer.zero_grad()
            loss.backward()
            th.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
            self.policy.optimizer.step()

        self._n_updates += gradient_steps

        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/loss", np.mean(losses))

    def double_q_next_values(self, next_observations: PyTorchObs) -> th.Tensor:
        """(B, 1) values of the next states: online network's argmax, target network's value."""
        next_actions = self.q_net(next_observations).argmax(dim=1, keepdim=True)
        return th.gather(self.q_net_target(next_observations), dim=1, index=next_actions)


class DuelingHead(nn.Module):
    """Value and advantage streams over the features: Q = V + A - mean_a(A).

    Subtracting the mean makes the split identifiable (a constant moved from A to V would
    otherwise leave Q unchanged and V meaningless) while keeping A's ranking, hence the argmax.
    """

    def __init__(
        self, features_dim: int, n_actions: int, net_arch: list[int], activation_fn: type[nn.Module]
    ) -> None:
        super().__init__()
        self.value_net = nn.Sequential(*create_mlp(features_dim, 1, net_arch, activation_fn))
        self.advantage_net = nn.Sequential(
            *create_mlp(features_dim, n_actions, net_arch, activation_fn)
        )

    def forward(self, features: th.Tensor) -> th.Tensor:
        advantages = self.advantage_net(features)
        return self.value_net(features) + advantages - advantages.mean(dim=1, keepdim=True)


class DuelingQNetwork(QNetwork):
    """SB3's QNetwork whose head (``self.q_net``) is a ``DuelingHead``; ``net_arch`` is per stream.

    The shared trunk is the features extractor (the navigation encoder).
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Discrete,
        features_extractor: BaseFeaturesExtractor,
        features_dim: int,
        net_arch: list[int] | None = None,
        activation_fn: type[nn.Module] = nn.ReLU,
        normalize_images: bool = True,
    ) -> None:
        super().__init__(
            observation_space,
            action_space,
            features_extractor,
            features_dim,
            net_arch,
            activation_fn,
            normalize_images,
        )
        # QNetwork.forward is self.q_net(features): replacing its MLP keeps SB3's forward/_predict.
        self.q_net = DuelingHead(
            self.features_dim, int(self.action_space.n), self.net_arch, self.activation_fn
        )


class DuelingDQNPolicy(DQNPolicy):
    """DQNPolicy whose online and target networks are ``DuelingQNetwork``s."""

    def make_q_net(self) -> DuelingQNetwork:
        # As DQNPolicy.make_q_net: separate features extractors for the online and target nets.
        net_args = self._update_features_extractor(self.net_args, features_extractor=None)
        return DuelingQNetwork(**net_args).to(self.device)


class DuelingCnnPolicy(DuelingDQNPolicy, CnnPolicy):
    """Dueling policy over images (CnnPolicy's defaults: NatureCNN)."""


class DuelingMultiInputPolicy(DuelingDQNPolicy, MultiInputPolicy):
    """Dueling policy over dict observations (MultiInputPolicy's defaults: CombinedExtractor)."""


class D3QN(DDQN):
    """Dueling Double DQN: DDQN whose policy aliases name the dueling policies."""

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {
        "MlpPolicy": DuelingDQNPolicy,
        "CnnPolicy": DuelingCnnPolicy,
        "MultiInputPolicy": DuelingMultiInputPolicy,
    }


class MirroredDictReplayBuffer(DictReplayBuffer):
    """SB3's DictReplayBuffer whose samples have a random half (``fraction``) mirrored left-right.

    A mirrored transition has both observations mirrored (`rl_nav.observation.mirror_grid`:
    the grid's rows (y, lateral) reversed and the people's vy channel(s) ``negate`` negated;
    the goal angle negated) and the action replaced by its mirror (same v, opposite w:
    `rl_nav.actions.mirrored_actions`); reward and done are kept (every reward term is
    symmetric). The mirroring happens at sampling, not at storage: storing a mirrored copy of
    every transition would double the buffer's memory (a transition holds two grids, 3.3 GB per
    100k) or halve how far back it reaches, while a flip of the sampled batch costs about 1 ms
    per gradient step. Each stored transition is replayed in either form, evenly.
    """

    def __init__(self, *args: Any, negate: tuple[int, ...] | list[int] = (3,),
                 fraction: float = 0.5, grid_key: str = "grid", goal_key: str = "goal",
                 **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        if not (isinstance(self.action_space, spaces.Discrete)
                and self.action_space.n == N_DISCRETE_ACTIONS):
            raise ValueError(f"mirroring needs the {N_DISCRETE_ACTIONS} discrete (v, w) actions,"
                             f" got {self.action_space}")
        if not 0.0 <= fraction <= 1.0:
            raise ValueError(f"fraction {fraction} outside [0, 1]")
        self.negate, self.fraction = tuple(int(c) for c in negate), float(fraction)
        self.grid_key, self.goal_key = grid_key, goal_key
        self.action_map = th.as_tensor(mirrored_actions(), device=self.device)

    def _get_samples(self, batch_inds: np.ndarray, env: Any = None  # type: ignore[override]
                     ) -> DictReplayBufferSamples:
        samples = super()._get_samples(batch_inds, env)
        n = len(batch_inds)
        chosen = np.random.permutation(n)[: int(round(self.fraction * n))]  # SB3 seeds np.random
        if len(chosen) == 0:
            return samples
        rows = th.as_tensor(chosen, device=self.device)
        for obs in (samples.observations, samples.next_observations):
            obs[self.grid_key][rows] = mirror_grid(obs[self.grid_key][rows], self.negate)
            obs[self.goal_key][rows] = mirror_goal(obs[self.goal_key][rows])
        actions = samples.actions.clone()
        actions[rows] = self.action_map[actions[rows].long()].to(actions.dtype)
        return samples._replace(actions=actions)


ALGORITHMS: dict[str, type[BaseAlgorithm]] = {
    "dqn": DQN,
    "ddqn": DDQN,
    "d3qn": D3QN,
    "ddpg": DDPG,
    "td3": TD3,
    "a2c": A2C,
    "sac": SAC,
    # beyond the seed's seven: SB3's PPO, the usual first choice for on-policy training, here
    # because it trains a usable policy within the hour on two cores (see policies/default.md)
    "ppo": PPO,
}

ActionKind = Literal["discrete", "continuous"]

# What each algorithm can act in. A2C does both; ACTION_KIND says which one this package uses.
SUPPORTED_ACTION_KINDS: dict[str, frozenset[str]] = {
    "dqn": frozenset({"discrete"}),
    "ddqn": frozenset({"discrete"}),
    "d3qn": frozenset({"discrete"}),
    "ddpg": frozenset({"continuous"}),
    "td3": frozenset({"continuous"}),
    "sac": frozenset({"continuous"}),
    "a2c": frozenset({"discrete", "continuous"}),
    "ppo": frozenset({"discrete", "continuous"}),
}

# A2C acts on the same 28 (v, w) pairs as the DQN family, so that on-policy vs off-policy is
# compared on one action set (its Gaussian policy over [-1, 1]^2 works too: pass "continuous").
ACTION_KIND: dict[str, ActionKind] = {
    name: "discrete" if "discrete" in kinds else "continuous"
    for name, kinds in SUPPORTED_ACTION_KINDS.items()
}

# Algorithms whose SB3 policies take share_features_extractor (the DQN family has one Q-network).
_ACTOR_CRITIC = frozenset({"a2c", "ppo", "ddpg", "td3", "sac"})


def algorithm(name: str) -> type[BaseAlgorithm]:
    """The algorithm class of ``name`` (case-insensitive), or a ValueError listing the names."""
    try:
        return ALGORITHMS[name.lower()]
    except KeyError:
        raise ValueError(f"unknown algorithm {name!r}; known: {sorted(ALGORITHMS)}") from None


def action_kind(name: str) -> ActionKind:
    """"discrete" (28 (v, w) pairs) or "continuous" ([-1, 1]^2): the action space ``name`` uses."""
    algorithm(name)
    return ACTION_KIND[name.lower()]


def is_discrete(name: str) -> bool:
    return action_kind(name) == "discrete"


def encoder_policy_kwargs(
    name: str, share_features_extractor: bool = True, **encoder_kwargs: Any
) -> dict[str, Any]:
    """``policy_kwargs`` putting the navigation encoder in ``name``'s MultiInputPolicy.

    Actor-critic algorithms get ``share_features_extractor`` (default True: one encoder for actor
    and critic). Note SB3's semantics for DDPG/TD3/SAC: with a shared extractor only the actor's
    loss trains it (the critic sees it detached); A2C trains it with its combined loss.
    """
    kwargs: dict[str, Any] = dict(
        features_extractor_class=NavigationEncoder, features_extractor_kwargs=dict(encoder_kwargs)
    )
    algorithm(name)
    if name.lower() in _ACTOR_CRITIC:
        kwargs["share_features_extractor"] = share_features_extractor
    return kwargs
