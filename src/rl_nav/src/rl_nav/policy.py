"""A trained navigation policy as the robot uses it: an SB3 checkpoint plus the settings it was
trained with, and ``act(observation) -> (v, w)``.

A checkpoint is ``NAME.zip`` (SB3's ``model.save``) with its settings beside it: ``NAME.yaml``,
or the training run's ``run.yaml`` one or two folders up (periodic checkpoints live in
``RUN/checkpoints/``). The settings name the algorithm, the action kind and the whole
`EnvConfig` (the observation must be built as in training), so a policy never runs with another
environment's observation by accident.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from spring_common.robot_model import BaseLimits

from rl_nav.actions import to_velocity
from rl_nav.agents import ALGORITHMS
from rl_nav.env_config import EnvConfig, env_config_from_mapping

DEFAULT_POLICY = Path(__file__).resolve().parents[2] / "policies" / "default.zip"


def settings_path(checkpoint: Path) -> Path:
    """Where the settings of ``checkpoint`` are (see the module docstring)."""
    checkpoint = Path(checkpoint)
    for candidate in (checkpoint.with_suffix(".yaml"), checkpoint.parent / "run.yaml",
                      checkpoint.parent.parent / "run.yaml"):
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f"{checkpoint}: no settings beside it ({checkpoint.stem}.yaml or a "
                            "run.yaml one or two folders up)")


def write_settings(path: Path, algo: str, action: str, env_config: EnvConfig,
                   **extra: Any) -> None:
    data = {"algo": algo, "action": action, "env": dataclasses.asdict(env_config), **extra}
    Path(path).write_text(yaml.safe_dump(data, sort_keys=False))


class Policy:
    """A loaded checkpoint (see the module docstring); deterministic ``act``."""

    def __init__(self, model: Any, algo: str, action_kind: str, env_config: EnvConfig,
                 limits: BaseLimits, path: Path | None = None) -> None:
        self.model, self.algo, self.action_kind = model, algo, action_kind
        self.env_config, self.limits, self.path = env_config, limits, path

    @classmethod
    def load(cls, path: str | Path, limits: BaseLimits | None = None) -> Policy:
        """``limits``: the base's (default the shipped ``base.yaml``)."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"no policy at {path}")
        settings = yaml.safe_load(settings_path(path).read_text())
        algo = settings["algo"]
        if algo not in ALGORITHMS:
            raise ValueError(f"{path}: unknown algorithm {algo!r}; known: {sorted(ALGORITHMS)}")
        env_config = env_config_from_mapping(settings["env"], f"{path} settings: env")
        if limits is None:
            from rl_nav.env import shipped_robot
            limits = shipped_robot()[1]
        model = ALGORITHMS[algo].load(path, device="cpu")
        return cls(model, algo, settings["action"], env_config, limits, path)

    def act(self, observation: dict[str, np.ndarray]) -> tuple[float, float]:
        action, _ = self.model.predict(observation, deterministic=True)
        return to_velocity(action, self.action_kind, self.limits,
                           self.env_config.control.allow_reverse)
