"""train.py end to end: every algorithm trains a few hundred steps and leaves a checkpoint that
`rl_nav.policy` (what evaluate.py and the RL server load) turns into (v, w) within the limits."""

from __future__ import annotations

import csv
import importlib.util
from pathlib import Path

import numpy as np
import pytest
import yaml
from rl_nav.agents import ALGORITHMS
from rl_nav.env import SocialNavEnv, shipped_robot
from rl_nav.policy import Policy
from rl_nav.training import episodes

NODES = Path(__file__).resolve().parents[2] / "nodes"
TINY_ENV = {"observation": {"size_m": 3.2, "resolution_m": 0.2}, "termination": {"max_steps": 40}}
TINY_ENCODER = "{features_dim: 16, cnn_channels: [4, 8], grid_features_dim: 16}"
OFF_POLICY = ["learning_starts=30", "buffer_size=400", "batch_size=8"]
SETTINGS = {"dqn": OFF_POLICY + ["target_update_interval=50"], "a2c": ["n_steps=8"],
            "ppo": ["n_steps=16", "batch_size=16", "n_epochs=1"]}
for name in ("ddqn", "d3qn"):
    SETTINGS[name] = SETTINGS["dqn"]
for name in ("ddpg", "td3", "sac"):
    SETTINGS[name] = OFF_POLICY


def load_node(name: str):
    spec = importlib.util.spec_from_file_location(name, NODES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def env_yaml(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("cfg") / "env.yaml"
    path.write_text(yaml.safe_dump(TINY_ENV))
    return path


def run_train(out: Path, env_yaml: Path, algo: str, steps: int, *extra: str) -> int:
    args = ["--algo", algo, "--steps", str(steps), "--seed", "3", "--out", str(out),
            "--env-config", str(env_yaml), "--no-progress", "--scenario", "n_people=[0, 2]",
            "--set", f"encoder={TINY_ENCODER}"]
    for item in SETTINGS[algo]:
        args += ["--set", item]
    return load_node("train").main(args + list(extra))


@pytest.mark.parametrize("algo", sorted(ALGORITHMS))
def test_every_algorithm_trains_and_its_checkpoint_drives(tmp_path, env_yaml, algo):
    assert run_train(tmp_path, env_yaml, algo, 120) == 0
    policy = Policy.load(tmp_path / "policy.zip")
    assert policy.algo == algo and policy.env_config.observation.size_m == 3.2
    settings = yaml.safe_load((tmp_path / "policy.yaml").read_text())
    assert settings["timesteps"] >= 120 and settings["wall_time_s"] > 0
    with open(tmp_path / "progress.csv") as f:
        assert "time/total_timesteps" in next(csv.reader(f))
    assert (tmp_path / "curve.png").stat().st_size > 1000
    env = SocialNavEnv(policy.action_kind, policy.env_config, robot=shipped_robot())
    obs, _ = env.reset(seed=0)
    _, limits = shipped_robot()
    for _ in range(5):
        v, w = policy.act(obs)
        assert 0.0 <= v <= limits.max_linear_mps and abs(w) <= limits.max_angular_radps
        obs, *_ = env.step(env.action_space.sample())


def test_two_processes_checkpoints_and_resume(tmp_path, env_yaml):
    """SubprocVecEnv with 2 workers, a periodic checkpoint, then a resumed run that keeps
    counting from it; the monitor files hold the episodes of both workers."""
    train_cfg = tmp_path / "train.yaml"
    cfg = yaml.safe_load((NODES.parent / "config" / "train.yaml").read_text())
    cfg["checkpoint_every"] = 100
    train_cfg.write_text(yaml.safe_dump(cfg))
    first = tmp_path / "first"
    assert run_train(first, env_yaml, "dqn", 200, "--envs", "2",
                     "--train-config", str(train_cfg)) == 0
    checkpoints = sorted((first / "checkpoints").glob("dqn_*_steps.zip"))
    assert checkpoints, "no periodic checkpoint"
    assert Policy.load(checkpoints[-1]).algo == "dqn"  # settings found in the run's run.yaml
    assert {p.name for p in (first / "monitor").glob("*.csv")} == {"0.monitor.csv",
                                                                   "1.monitor.csv"}
    table = episodes(first)
    assert len(table) >= 2 and np.all(np.diff(table["t"]) >= 0)
    second = tmp_path / "second"
    assert run_train(second, env_yaml, "dqn", 100, "--resume", str(first / "policy.zip")) == 0
    assert yaml.safe_load((second / "policy.yaml").read_text())["timesteps"] >= 300


def test_bad_arguments_are_a_clear_error(tmp_path, env_yaml, capsys):
    assert run_train(tmp_path, env_yaml, "dqn", 50, "--scenario", "n_peple=3") == 2
    assert "unknown key 'n_peple'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        load_node("train").main(["--algo", "ppo2", "--steps", "10"])
