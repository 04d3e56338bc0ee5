"""evaluate.py and compare.py end to end on 1-2 short episodes with a tiny DQN policy (trained
200 steps here, saved as the robot loads it): the tables, the CSV, the PNG; bad arguments."""

from __future__ import annotations

import csv
import runpy
import sys
from pathlib import Path

import pytest
from rl_nav.agents import ALGORITHMS, encoder_policy_kwargs
from rl_nav.env import SocialNavEnv
from rl_nav.env_config import env_config_from_mapping
from rl_nav.evaluation import compare_main, evaluate_main
from rl_nav.policy import Policy, write_settings

NODES = Path(__file__).resolve().parents[2] / "nodes"
TINY_ENV = {"observation": {"size_m": 3.2, "resolution_m": 0.2}, "termination": {"max_steps": 25}}


@pytest.fixture(scope="module")
def tiny_policy(tmp_path_factory) -> Path:
    """A DQN trained 200 steps on a 16 x 16 grid, saved with its settings beside it."""
    folder = tmp_path_factory.mktemp("policy")
    config = env_config_from_mapping(TINY_ENV)
    env = SocialNavEnv("discrete", config)
    model = ALGORITHMS["dqn"]("MultiInputPolicy", env, learning_starts=50, buffer_size=300,
                              batch_size=8, seed=0, policy_kwargs=encoder_policy_kwargs(
                                  "dqn", features_dim=16, cnn_channels=(4, 8),
                                  grid_features_dim=16))
    model.learn(total_timesteps=200)
    model.save(folder / "tiny.zip")
    write_settings(folder / "tiny.yaml", "dqn", "discrete", config)
    assert Policy.load(folder / "tiny.zip").env_config.termination.max_steps == 25
    return folder / "tiny.zip"


def run_node(name: str, argv: list[str], monkeypatch) -> int:
    """The executable itself (nodes/NAME.py as __main__), in this process."""
    monkeypatch.setattr(sys, "argv", [f"{name}.py", *argv])
    with pytest.raises(SystemExit) as done:
        runpy.run_path(str(NODES / f"{name}.py"), run_name="__main__")
    return done.value.code


def test_evaluate_prints_the_table_and_writes_the_csv(tiny_policy, tmp_path, monkeypatch,
                                                       capsys):
    assert run_node("evaluate", [str(tiny_policy), "--episodes", "2", "--seed", "4",
                                 "--out", str(tmp_path)], monkeypatch) == 0
    out = capsys.readouterr()
    assert "### tiny on the standard evaluation set (2 episodes)" in out.out
    assert "| success rate |" in out.out and "| path irregularity (rad/m) |" in out.out
    assert "episode 2/2 (scenario 10001)" in out.err
    rows = list(csv.DictReader((tmp_path / "evaluate_tiny.csv").open()))
    assert [r["scenario_seed"] for r in rows] == ["10000", "10001"]
    assert all(r["controller"] == "tiny" and float(r["period_s"]) == 0.2 for r in rows)
    assert all(int(float(r["steps"])) <= 25 for r in rows)  # the policy's own time limit
    assert (tmp_path / "evaluate_tiny.md").read_text() in out.out


def test_compare_runs_both_controllers_and_draws_them(tiny_policy, tmp_path, capsys):
    assert compare_main(["--episodes", "1", "--policy", str(tiny_policy),
                         "--out", str(tmp_path / "cmp")]) == 0
    out = capsys.readouterr().out
    for title in ("### mpc (1 episodes)", "### tiny (1 episodes)", "### side by side"):
        assert title in out
    assert "| metric | mpc | tiny |" in out
    rows = list(csv.DictReader((tmp_path / "cmp" / "compare.csv").open()))
    assert [r["controller"] for r in rows] == ["mpc", "tiny"]
    assert [float(r["period_s"]) for r in rows] == [0.1, 0.2]
    assert float(rows[0]["duration_s"]) <= 25 * 0.2 + 1e-6  # the env's limit holds for the MPC
    png = tmp_path / "cmp" / "compare.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000


def test_bad_arguments_are_usage_errors(tiny_policy, tmp_path, capsys):
    with pytest.raises(SystemExit) as bad:
        evaluate_main([str(tmp_path / "missing.zip")])
    assert bad.value.code == 2 and "no policy file" in capsys.readouterr().err
    with pytest.raises(SystemExit) as bad:
        evaluate_main([str(tiny_policy), "--episodes", "0"])
    assert bad.value.code == 2 and "the standard evaluation set has 1 to 100" in (
        capsys.readouterr().err)
