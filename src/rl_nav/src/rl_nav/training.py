"""Training runs (`nodes/train.py`): vectorised environments, an SB3 agent with the navigation
encoder, logs, checkpoints, resume, and the training curve.

A run writes into its folder ``OUT``:

- ``run.yaml``: algorithm, action kind, environment and scenario settings, hyperparameters, seed
  (`rl_nav.policy` reads it to rebuild the observation);
- ``progress.csv`` and ``tb/`` (TensorBoard): SB3's logger, with ``rollout/success_rate`` from
  the env's ``is_success``;
- ``monitor/*.monitor.csv``: one line per episode (reward, length, success, collisions);
- ``checkpoints/ALGO_STEPS_steps.zip`` every ``checkpoint_every`` steps, ``policy.zip`` at the
  end (with ``policy.yaml``, the same settings plus the wall time), ``curve.png``.
"""

from __future__ import annotations

import csv
import dataclasses
import glob
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from stable_baselines3.common.callbacks import CheckpointCallback
from stable_baselines3.common.logger import configure
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv

from rl_nav.agents import ALGORITHMS, MirroredDictReplayBuffer, action_kind, encoder_policy_kwargs
from rl_nav.env_config import EnvConfig, load_env_config
from rl_nav.observation import lateral_channels
from rl_nav.policy import write_settings
from rl_nav.scenarios import ScenarioConfig

DEFAULT_TRAIN_CONFIG = Path(__file__).resolve().parents[2] / "config" / "train.yaml"
MONITOR_KEYS = ("is_success", "collisions")
# the algorithms whose replay can be mirrored (`mirror` in their train.yaml section)
MIRRORED = frozenset({"dqn", "ddqn", "d3qn"})


def load_train_config(path: str | Path | None = None) -> dict[str, Any]:
    return yaml.safe_load(Path(path or DEFAULT_TRAIN_CONFIG).read_text())


def scenario_config(mapping: Mapping[str, Any]) -> ScenarioConfig:
    """`ScenarioConfig` from YAML (lists become the tuples the dataclass uses)."""
    fields = {f.name for f in dataclasses.fields(ScenarioConfig)}
    unknown = sorted(set(mapping) - fields)
    if unknown:
        raise ValueError(f"scenario: unknown key '{unknown[0]}'; allowed: {', '.join(fields)}")
    return ScenarioConfig(**{k: tuple(v) if isinstance(v, list) else v
                             for k, v in mapping.items()})


def _make_env(rank: int, seed: int, action: str, env_config: EnvConfig,
              scenarios: ScenarioConfig, monitor_dir: Path | None):
    def thunk():
        from rl_nav.env import SocialNavEnv  # in the worker process
        env = SocialNavEnv(action, env_config, scenario_config=scenarios)
        env.reset(seed=seed + rank)
        path = str(monitor_dir / f"{rank}") if monitor_dir is not None else None
        return Monitor(env, path, info_keywords=MONITOR_KEYS)
    return thunk


def make_vec_env(n_envs: int, seed: int, action: str, env_config: EnvConfig,
                 scenarios: ScenarioConfig, monitor_dir: Path | None = None) -> VecEnv:
    """``n_envs`` environments, in as many processes (`SubprocVecEnv`) when more than one."""
    if monitor_dir is not None:
        monitor_dir.mkdir(parents=True, exist_ok=True)
    thunks = [_make_env(i, seed, action, env_config, scenarios, monitor_dir)
              for i in range(n_envs)]
    return SubprocVecEnv(thunks, start_method="forkserver") if n_envs > 1 else DummyVecEnv(thunks)


def hyperparameters(algo: str, train_config: Mapping[str, Any],
                    overrides: Mapping[str, Any]) -> dict[str, Any]:
    """The algorithm's section of train.yaml with ``overrides``; ``encoder`` is split off."""
    kwargs = dict(train_config["algorithms"].get(algo) or {})
    kwargs.update(overrides)
    return kwargs


def replay_buffer_settings(algo: str, mirror: bool, env_config: EnvConfig) -> dict[str, Any]:
    """The replay buffer's keyword arguments for the DQN family: the mirrored buffer (`mirror`
    true) or SB3's own (None: a resumed checkpoint's saved class is replaced either way)."""
    if algo not in MIRRORED:
        if mirror:
            raise ValueError(f"mirror: only the DQN family ({', '.join(sorted(MIRRORED))}) "
                             f"mirrors its replay, not {algo}")
        return {}
    if not isinstance(mirror, bool):
        raise ValueError(f"mirror: true or false, got {mirror!r}")
    if not mirror:
        return {"replay_buffer_class": None, "replay_buffer_kwargs": {}}
    return {"replay_buffer_class": MirroredDictReplayBuffer,
            "replay_buffer_kwargs": {"negate": lateral_channels(env_config.observation)}}


def train(algo: str, steps: int, seed: int, out: str | Path, n_envs: int = 1,
          env_config: EnvConfig | str | Path | None = None,
          train_config: Mapping[str, Any] | None = None,
          overrides: Mapping[str, Any] | None = None,
          scenario_overrides: Mapping[str, Any] | None = None,
          resume: str | Path | None = None, progress_bar: bool = True,
          torch_threads: int = 1) -> Path:
    """Train ``algo`` for ``steps`` environment steps; returns the path of ``policy.zip``.

    ``torch_threads``: the learner's; 1 by default, since the environments' processes share
    the same few cores (torch's spinning worker threads would compete with them).
    """
    import torch
    torch.set_num_threads(torch_threads)
    algo = algo.lower()
    if algo not in ALGORITHMS:
        raise ValueError(f"unknown algorithm {algo!r}; choose from {sorted(ALGORITHMS)}")
    if steps < 1 or n_envs < 1:
        raise ValueError("need steps >= 1 and envs >= 1")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    env_config = (env_config if isinstance(env_config, EnvConfig)
                  else load_env_config(env_config))
    train_config = dict(train_config or load_train_config())
    scenario_map = {**(train_config.get("scenario") or {}), **(scenario_overrides or {})}
    scenarios = scenario_config(scenario_map)
    kind = action_kind(algo)
    hyper = hyperparameters(algo, train_config, overrides or {})
    encoder = hyper.pop("encoder", {}) or {}
    buffer = replay_buffer_settings(algo, hyper.get("mirror", False), env_config)
    settings = {"seed": seed, "n_envs": n_envs, "steps": steps, "hyperparameters": hyper,
                "encoder": encoder, "scenario": scenario_map}
    write_settings(out / "run.yaml", algo, kind, env_config, **settings)
    env = make_vec_env(n_envs, seed, kind, env_config, scenarios, out / "monitor")
    try:
        cls = ALGORITHMS[algo]
        if resume is not None:  # --set values override the checkpoint's own (SB3's load)
            given = {k: v for k, v in (overrides or {}).items() if k != "mirror"}
            model = cls.load(resume, env=env, device="cpu", **given, **buffer)
        else:
            sb3_kwargs = {k: v for k, v in hyper.items() if k != "mirror"}  # mirror: the buffer
            model = cls("MultiInputPolicy", env, seed=seed, device="cpu", verbose=0,
                        policy_kwargs=encoder_policy_kwargs(algo, **encoder), **sb3_kwargs,
                        **buffer)
        model.set_logger(configure(str(out), ["csv", "tensorboard"]))
        every = max(1, int(train_config.get("checkpoint_every", 50_000)) // n_envs)
        checkpoints = CheckpointCallback(every, str(out / "checkpoints"), name_prefix=algo)
        t0 = time.perf_counter()
        model.learn(total_timesteps=steps, callback=checkpoints, progress_bar=progress_bar,
                    reset_num_timesteps=resume is None)
        wall_s = time.perf_counter() - t0
        model.logger.record("time/total_timesteps", model.num_timesteps)
        model.logger.dump(model.num_timesteps)  # a last row, however short the run
    finally:
        env.close()
    model.save(out / "policy.zip")
    write_settings(out / "policy.yaml", algo, kind, env_config, **settings,
                   timesteps=int(model.num_timesteps), wall_time_s=round(wall_s, 1),
                   resumed_from=str(resume) if resume is not None else None)
    plot_curve(out / "curve.png", (out, None))
    return out / "policy.zip"


def episodes(run: str | Path) -> np.ndarray:
    """The run's episodes from its monitor files, in time order: a structured array with
    ``t`` (s since the start), ``l`` (steps), ``r`` (return), ``is_success``."""
    rows = []
    for path in glob.glob(str(Path(run) / "monitor" / "*.monitor.csv")):
        with open(path) as f:
            f.readline()  # Monitor's JSON header
            for row in csv.DictReader(f):
                rows.append((float(row["r"]), float(row["l"]), float(row["t"]),
                             float(row["is_success"] == "True"), float(row["collisions"])))
    dtype = [("r", float), ("l", float), ("t", float), ("is_success", float),
             ("collisions", float)]
    return np.sort(np.array(rows, dtype=dtype), order="t")


def plot_curve(png: str | Path, *segments: tuple[str | Path, int | None],
               window: int = 100) -> None:
    """Success rate and return (running means over ``window`` episodes) against env steps.

    ``segments``: (run folder, steps kept or None for all) in training order; a resumed run
    continues the previous one's curve (``(first, 150_000), (resumed, None)``: the first run up
    to the checkpoint that was resumed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lengths, returns, successes = [], [], []
    for run, keep in segments:
        table = episodes(run)
        if keep is not None:
            table = table[np.cumsum(table["l"]) <= keep]
        lengths.append(table["l"])
        returns.append(table["r"])
        successes.append(table["is_success"])
    steps, r, ok = (np.cumsum(np.concatenate(lengths)), np.concatenate(returns),
                    np.concatenate(successes))
    fig, (ax_s, ax_r) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    if len(steps):
        k = min(window, len(steps))
        kernel = np.ones(k) / k
        ax_s.plot(steps[k - 1:], np.convolve(ok, kernel, mode="valid"))
        ax_r.plot(steps[k - 1:], np.convolve(r, kernel, mode="valid"))
    for _run, keep in segments[:-1]:
        if keep is not None:
            ax_s.axvline(keep, color="grey", lw=0.8, ls="--")
    ax_s.set_ylabel(f"success (mean of {window})")
    ax_s.set_ylim(0, 1)
    ax_r.set_ylabel("episode return")
    ax_r.set_xlabel("environment steps")
    ax_s.set_title("training: " + " + ".join(Path(run).name for run, _ in segments))
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)
