"""`./spring eval`'s core: the campaign's scenarios, the worst episodes, success by the number of
people, and the command end to end on a few short episodes of both controllers (the shipped
policy, the MPC): the results folder's files and numbers that hold together."""

from __future__ import annotations

import csv
import json
import math
import re

import numpy as np
import pytest
from rl_nav.campaign import (
    campaign_main,
    campaign_scenarios,
    scenario_row,
    success_by_people,
    worst_episodes,
)
from rl_nav.metrics import TABLE
from rl_nav.scenarios import GOAL_KINDS

ROBOT_R = 0.3


def test_the_campaign_draws_the_whole_family_reproducibly():
    scenarios = campaign_scenarios(30, seed=500, robot_radius_m=ROBOT_R)
    assert [s.seed for s in scenarios] == list(range(500, 530))
    assert campaign_scenarios(2, 500, ROBOT_R) == scenarios[:2]
    rows = [scenario_row(s) for s in scenarios]
    assert all(0 <= r["n_people"] <= 20 for r in rows)
    assert max(r["n_people"] for r in rows) >= 10
    assert {r["goal_kind"] for r in rows} == set(GOAL_KINDS)
    assert any(r["narrow_passage"] for r in rows) and not all(r["narrow_passage"] for r in rows)
    for key in ("n_walking", "n_seated", "n_groups"):
        assert any(r[key] for r in rows), key
    with pytest.raises(ValueError, match="episodes=0"):
        campaign_scenarios(0, 500, ROBOT_R)


def row(success=1.0, collision=0.0, person=0.0, d=1.0, n_people=3):
    return {"success": success, "collision": collision, "person_collision": person,
            "min_distance_people_m": d, "n_people": n_people}


def test_the_worst_episodes_come_first():
    rows = [row(d=0.9), row(success=0.0, collision=1.0), row(d=math.nan),
            row(success=0.0, collision=1.0, person=1.0), row(success=0.0, d=2.0), row(d=0.2)]
    assert worst_episodes(rows, 6) == [3, 1, 4, 5, 0, 2]
    assert worst_episodes(rows, 2) == [3, 1]


def test_success_by_the_number_of_people():
    rows = [row(n_people=0), row(success=0.0, n_people=4), row(n_people=12), row(n_people=20)]
    bins = success_by_people(rows, ((0, 4), (5, 9), (10, 20)))
    assert bins[0][0] == 0.5 and bins[0][3] == 2
    assert math.isnan(bins[1][0]) and bins[1][3] == 0
    assert bins[2][:1] == (1.0,) and bins[2][3] == 2 and bins[2][1] < 1.0  # Wilson, not [1, 1]


def table_rows(markdown: str) -> dict[str, tuple[float, float, float, int]]:
    """label -> (mean, low, high, n) from a `markdown_table` (NaN where '-')."""
    out = {}
    for line in markdown.splitlines():
        m = re.match(r"\| (.+?) \| (\S+) \| (?:\[(\S+), (\S+)\]|-) \| (\d+) \|$", line)
        if m:
            num = [math.nan if v in (None, "-") else float(v) for v in m.group(2, 3, 4)]
            out[m.group(1)] = (*num, int(m.group(5)))
    return out


def test_eval_writes_the_results_folder(tmp_path, capsys):
    out = tmp_path / "results"
    assert campaign_main(["--episodes", "3", "--seed", "20000", "--max-steps", "15",
                          "--worst", "2", "--out", str(out)]) == 0
    printed = capsys.readouterr()
    assert "### side by side" in printed.out and "episode 3/3 (scenario 20002" in printed.err
    for name in ("mpc.md", "rl.md", "summary.md", "episodes.csv", "episodes.json",
                 "distributions.png", "worst_mpc.png", "worst_rl.png", "success_vs_people.png"):
        assert (out / name).is_file(), name
    for png in out.glob("*.png"):
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    rows = list(csv.DictReader((out / "episodes.csv").open()))
    assert [(r["controller"], r["episode"]) for r in rows] == [
        ("mpc", "0"), ("mpc", "1"), ("mpc", "2"), ("rl", "0"), ("rl", "1"), ("rl", "2")]
    assert [r["scenario_seed"] for r in rows[:3]] == ["20000", "20001", "20002"]
    assert all(float(r["duration_s"]) <= 15 * 0.2 + 1e-6 for r in rows)  # --max-steps held
    for r in rows:
        outcome = [float(r[k]) for k in ("success", "collision", "timeout", "gave_up")]
        assert sum(outcome) == 1 and set(outcome) <= {0.0, 1.0}
        assert 0 <= float(r["intimate_time_s"]) <= float(r["personal_time_s"]) <= float(
            r["social_time_s"]) <= float(r["duration_s"]) + 1e-9
    data = json.loads((out / "episodes.json").read_text())
    assert data["meta"]["controllers"] == ["mpc", "rl"] and data["meta"]["max_steps"] == 15
    assert data["meta"]["timing"]["mpc"]["episodes_per_cpu_s"] > 0
    assert len(data["episodes"]) == 6 and all(e["outcome"] for e in data["episodes"])
    for name in ("mpc", "rl"):
        table = table_rows((out / f"{name}.md").read_text())
        assert len(table) == len(TABLE)
        for label, (mean, low, high, n) in table.items():
            assert n <= 3, label
            if math.isfinite(low):  # the interval holds the mean (printed to 3 decimals)
                assert low - 1e-3 <= mean <= high + 1e-3, (name, label)
        rates = [m.label for m in TABLE if m.rate]
        assert len(rates) == 8  # the outcomes, and the episodes with an intimate intrusion
        for label in rates:
            mean, low, high, n = table[label]
            assert n == 3 and 0 <= low <= mean <= high <= 1, (name, label)
        for key in ("sii_max",):
            values = [float(r[key]) for r in rows if r["controller"] == name]
            assert all(0 < v <= 1 for v in values if np.isfinite(v))


def test_bad_arguments_are_usage_errors(tmp_path, capsys):
    with pytest.raises(SystemExit) as bad:
        campaign_main(["--episodes", "0", "--out", str(tmp_path)])
    assert bad.value.code == 2 and "--episodes 0" in capsys.readouterr().err
    with pytest.raises(SystemExit) as bad:
        campaign_main(["--worst", "-1", "--out", str(tmp_path)])
    assert bad.value.code == 2 and "--worst -1" in capsys.readouterr().err
    with pytest.raises(SystemExit) as bad:
        campaign_main(["--controller", "rl", "--policy", str(tmp_path / "none.zip")])
    assert bad.value.code == 2 and "no policy file" in capsys.readouterr().err
