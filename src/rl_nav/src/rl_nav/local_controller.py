"""A trained policy as the social navigation's local controller (ROS-free).

`RLController` plugs into ``social_mpc_nav``'s `Navigator` in place of the MPC
(`social_mpc_nav.local_control.LocalController`): the Navigator keeps everything around the
controller (goal validation, approach poses, the global path and its waypoints, timeout, the
progress watchdog, target memory, the final turn in place, GUIDE's limit, the safety stop and
the base's limits), so the RL server answers goals exactly as the MPC server does. Each step the
controller builds the policy's observation as in training (`rl_nav.observation`, with the
policy's own ``env_config.observation``): the static map, the people (velocities if the policy
was trained with them) and the point to steer to (the Navigator's waypoint, or the final pose
for a policy trained on ``goal: final``); then ``policy.act`` and a clip to the base's bounds.

A decision holds for the policy's ``control.period_s`` (0.2 s in training) although the
Navigator steps at its own rate (10 Hz): the policy sees the timing it was trained with.

The last few centimetres: a training episode ends once the robot is within the policy's
``termination.goal_tolerance_m`` (0.3 m) of the goal, so the policy never acted inside that
circle, while a pose goal asks for ``modes.goal_tolerance_m`` (0.15 m). Inside it (the waypoint
being the final pose) the controller steers straight onto the point instead, turning toward it
and driving at ``final_gain_per_s`` times the distance when facing it; then the Navigator turns
in place to the goal's yaw as with the MPC.

Example::

    nav = Navigator(config, bounds, RLController(Policy.load(DEFAULT_POLICY), bounds))
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from ari_fake_robot.people_params import PeopleSimParams
from social_mpc_nav.grid import Grid
from social_mpc_nav.local_control import ControlInput
from spring_common.people import wrap_angle

from rl_nav.env_config import EnvConfig
from rl_nav.observation import ObservationBuilder
from social_mpc_nav.config import NavConfig, RobotBounds

# the simulated people's body radius: the size of the discs the policy saw in training
TRAINED_PERSON_RADIUS_M = PeopleSimParams().person_radius_m


class PolicyLike(Protocol):
    """What the controller needs of `rl_nav.policy.Policy`."""

    algo: str
    action_kind: str
    env_config: EnvConfig

    def act(self, observation: dict[str, np.ndarray]) -> tuple[float, float]: ...


class RLController:
    """See the module docstring. Raises ValueError for a policy whose observation the robot
    cannot give (channel 0 from a simulated range sensor)."""

    def __init__(self, policy: PolicyLike, bounds: RobotBounds,
                 person_radius_m: float = TRAINED_PERSON_RADIUS_M,
                 final_gain_per_s: float = 1.5) -> None:
        o = policy.env_config.observation
        if o.obstacles != "static_map":
            raise ValueError(f"policy {self._label(policy)}: trained with observation.obstacles "
                             f"{o.obstacles!r}; the RL server builds channel 0 from the static "
                             "map only (train with obstacles: static_map)")
        self.policy, self.bounds, self.obs_cfg = policy, bounds, o
        self.builder = ObservationBuilder(o, person_radius_m)
        self.period_s = policy.env_config.control.period_s
        self.trained_radius_m = policy.env_config.termination.goal_tolerance_m
        self.final_gain_per_s = final_gain_per_s
        self.name = f"RL policy {self._label(policy)}"
        self.last_observation: dict[str, np.ndarray] | None = None
        self._held: tuple[float, tuple[float, float]] | None = None  # (t_s, command)

    @staticmethod
    def _label(policy: PolicyLike) -> str:
        path = getattr(policy, "path", None)
        return f"{policy.algo}" + (f" ({Path(path).name})" if path is not None else "")

    def reset(self) -> None:
        self._held = None
        self.last_observation = None

    def warm_up(self) -> None:
        """One decision on an empty scene (torch's first call is the slow one)."""
        mask = Grid(np.zeros((10, 10), bool), -0.5, -0.5, 0.1)
        self.policy.act(self.builder.build((0.0, 0.0, 0.0), mask, [], (1.0, 0.0)))

    def observation(self, inp: ControlInput) -> dict[str, np.ndarray]:
        """The policy's observation of this step (see the module docstring)."""
        moving = self.obs_cfg.people_source == "true"  # tracks carry velocities, as in training
        people = [(p.x, p.y, p.vx if moving else 0.0, p.vy if moving else 0.0)
                  for p in inp.people]
        target = inp.waypoint if self.obs_cfg.goal == "waypoint" else inp.final[:2]
        return self.builder.build(inp.pose, inp.static_mask, people, target)

    def control(self, inp: ControlInput) -> tuple[float, float]:
        final_xy = inp.final[:2]
        if (math.dist(inp.waypoint, final_xy) < 1e-6
                and math.dist(inp.pose[:2], final_xy) < self.trained_radius_m):
            self._held = None
            return self.final_approach(inp.pose, final_xy)
        if self._held is not None and inp.t_s - self._held[0] < self.period_s - 1e-6:
            return self._held[1]
        self.last_observation = self.observation(inp)
        v, w = self.policy.act(self.last_observation)
        command = self.bounds.clamp(float(v), float(w))
        self._held = (inp.t_s, command)
        return command


    def final_approach(self, pose, goal_xy) -> tuple[float, float]:
        """Onto ``goal_xy`` inside the trained success radius (see the module docstring)."""
        x, y, yaw = pose
        distance = math.hypot(goal_xy[0] - x, goal_xy[1] - y)
        err = wrap_angle(math.atan2(goal_xy[1] - y, goal_xy[0] - x) - yaw)
        v = self.final_gain_per_s * distance * math.cos(err) if abs(err) < math.pi / 4 else 0.0
        return self.bounds.clamp(v, self.final_gain_per_s * err)


def rl_controller(config: NavConfig, bounds: RobotBounds, params: Mapping[str, Any]
                  ) -> RLController:
    """The node's controller factory (``social_mpc_nav.ros_node.SocialMpcNode``): the policy of
    the private parameter ``policy`` (a checkpoint path; empty or unset: `DEFAULT_POLICY`); the
    final approach's gain is the final turn's, ``modes.rotate_gain``."""
    from rl_nav.policy import DEFAULT_POLICY, Policy  # noqa: PLC0415 - torch and SB3: heavy

    path = params.get("policy") or DEFAULT_POLICY
    if not isinstance(path, str | Path):
        raise ValueError(f"~policy: {path!r} is not a path to a policy checkpoint (.zip)")
    try:
        policy = Policy.load(Path(path).expanduser())
    except (FileNotFoundError, KeyError) as err:
        raise ValueError(f"~policy: cannot load {path}: {err}") from err
    return RLController(policy, bounds, final_gain_per_s=config.modes.rotate_gain)
