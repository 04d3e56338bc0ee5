"""Social-navigation campaigns: each controller on the same seeded episodes, sim-direct (ROS-free).

What ``./spring eval`` (``nodes/campaign.py``) runs. Episode i (0-based) is the scenario
``generate_scenario(seed + i, robot radius, ScenarioConfig())``: the whole waiting-room family
(0-20 people standing, seated, walking (crossing, overtaking, head-on) and in groups; half the
rooms split by a wall with one narrow doorway; goals as poses, persons and groups, a person or
group goal being the approach pose that the MPC's JOIN mode picks). Its simulation is seeded
with ``seed + i`` as well, so every controller meets the same world, start, goal and people,
started alike. The controllers run as the robot runs them, inside the social navigation's
Navigator on the env's `Simulation` (`episodes.MpcRunner`): ``mpc`` with its MPC, ``rl`` with a
policy as the RL Navigate server's local controller (`rl_nav.local_controller.RLController`;
the shipped policy by default), so both get the same global path, progress watchdog, safety
check and final turn. Both end by the env's rule (goal within 0.3 m, a refused base step, the
time limit) or by the Navigator's own end (e.g. ``unreachable``). A policy through the env
itself, as in training, is `evaluate.py`'s (`episodes.run_policy`). Every figure is computed
from the simulation's ground truth (`rl_nav.metrics`).

The results folder (`write_results`):

- ``<controller>.md``: the markdown table of every metric: mean, 95 % interval, n (the
  percentile bootstrap for means, Wilson's score interval for rates: `metrics.summarise`);
- ``summary.md``: those tables, the controllers side by side, the timing;
- ``episodes.csv`` and ``episodes.json``: a row per controller and episode (the scenario's
  make-up, the outcome and its message, every metric; JSON ``null`` for an undefined value)
  and, in the JSON, ``meta`` (the command's settings; per controller its CPU and wall time,
  episodes per CPU second);
- ``distributions.png`` (every table metric, a box per controller), ``worst_<controller>.png``
  (the worst episodes over their maps: `worst_episodes`), ``success_vs_people.png`` (the
  success rate and its Wilson interval per bin of the number of people present).

Example::

    scenarios = campaign_scenarios(20, seed=20_000, robot_radius_m=env.robot_radius_m)
    records, spent = run_episodes({"mpc": MpcRunner(env).run}, scenarios, seed=20_000)
    write_results("eval_results", scenarios, records, spent)
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from rl_nav.env import SocialNavEnv
from rl_nav.env_config import EnvConfig, load_env_config
from rl_nav.episodes import EpisodeRecord, MpcRunner, shipped_nav_config
from rl_nav.evaluation import Runner, load_policy, log, run_episodes
from rl_nav.local_controller import RLController
from rl_nav.metrics import (
    BOOTSTRAP_RESAMPLES,
    TABLE,
    episode_row,
    markdown_comparison,
    markdown_table,
    summarise_values,
    write_csv,
)
from rl_nav.scenarios import Scenario, ScenarioConfig, generate_scenario
from social_mpc_nav.config import RobotBounds

CONTROLLERS = ("mpc", "rl")
DEFAULT_EPISODES = 500
DEFAULT_SEED = 20_000          # scenario seeds 20000.. (the standard set holds 10000..10099)
INTERVAL = "bootstrap"         # the means' intervals (rates: Wilson's), see rl_nav.metrics
PEOPLE_BINS = ((0, 4), (5, 9), (10, 14), (15, 20))


def campaign_scenarios(episodes: int, seed: int, robot_radius_m: float,
                       config: ScenarioConfig | None = None) -> list[Scenario]:
    """Scenarios ``seed .. seed + episodes - 1`` of the family ``config`` (default: all of it)."""
    if episodes < 1:
        raise ValueError(f"episodes={episodes}: need at least 1")
    cfg = config or ScenarioConfig()
    return [generate_scenario(seed + i, robot_radius_m, cfg) for i in range(episodes)]


def scenario_row(scenario: Scenario) -> dict[str, Any]:
    """What an episode holds: its people by role, its groups, a narrow passage, the goal kind."""
    people = scenario.spec.get("people", [])
    walking = sum(1 for p in people if "motion" in p)
    seated = sum(1 for p in people if p.get("posture") == "sitting")
    grouped = sum(len(g["members"]) for g in scenario.spec.get("groups", []))
    return {"n_people": len(people), "n_walking": walking, "n_seated": seated,
            "n_grouped": grouped, "n_groups": len(scenario.spec.get("groups", [])),
            "narrow_passage": int(len(scenario.spec["walls"]) > 1),
            "goal_kind": scenario.goal_kind, "target_id": scenario.target_id or ""}


def worst_episodes(rows: Sequence[Mapping[str, float]], k: int) -> list[int]:
    """The ``k`` worst episodes, worst first: a collision with a person, then any collision,
    then any other failure, then by the least edge distance to people (undefined: last)."""
    def badness(i: int) -> tuple[float, ...]:
        r = rows[i]
        d = r["min_distance_people_m"]
        return (-r["person_collision"], -r["collision"], r["success"],
                d if math.isfinite(d) else math.inf)
    return sorted(range(len(rows)), key=badness)[:k]


def success_by_people(rows: Sequence[Mapping[str, Any]],
                      bins: Sequence[tuple[int, int]] = PEOPLE_BINS
                      ) -> list[tuple[float, float, float, int]]:
    """Per bin (lo..hi people, inclusive): the success rate, its Wilson interval, n."""
    out = []
    for lo, hi in bins:
        s = summarise_values([r["success"] for r in rows if lo <= r["n_people"] <= hi], rate=True)
        out.append((s.mean, s.low, s.high, s.n))
    return out


def _json_safe(v: Any) -> Any:
    """``v`` with every non-finite float as None (strict JSON has no NaN)."""
    if isinstance(v, Mapping):
        return {k: _json_safe(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_json_safe(x) for x in v]
    return None if isinstance(v, float) and not math.isfinite(v) else v


def write_results(out: str | Path, scenarios: Sequence[Scenario],
                  records: Mapping[str, Sequence[EpisodeRecord]],
                  spent: Mapping[str, Mapping[str, float]],
                  meta: Mapping[str, Any] | None = None, worst: int = 6) -> list[Path]:
    """The results folder described in the module doc; returns the files written. ``spent``:
    each controller's ``wall_s`` and ``cpu_s`` (`evaluation.run_episodes`)."""
    from rl_nav.figures import (  # noqa: PLC0415 - matplotlib only here
        distributions_figure,
        episodes_figure,
        rate_by_bins_figure,
    )

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = {name: [{"controller": name, "episode": i, **scenario_row(s), **episode_row(r)}
                   for i, (s, r) in enumerate(zip(scenarios, recs, strict=True))]
            for name, recs in records.items()}
    n = len(scenarios)
    timing = {name: {**spent[name],
                     "episodes_per_cpu_s": n / spent[name]["cpu_s"] if spent[name]["cpu_s"] > 0
                     else math.nan,
                     "simulated_s": float(sum(r.t_s[-1] - r.t_s[0] for r in records[name]))}
              for name in records}
    written = []
    tables = []
    for name, r in rows.items():
        table = markdown_table(r, f"{name}, waiting-room family", interval=INTERVAL)
        tables.append(table)
        written.append(out / f"{name}.md")
        written[-1].write_text(table)
    times = "\n".join(f"- {k}: {n} episodes, {t['simulated_s']:.0f} s simulated, in "
                      f"{t['cpu_s']:.1f} s of CPU ({t['episodes_per_cpu_s']:.3f} episodes per "
                      f"CPU second), {t['wall_s']:.1f} s wall" for k, t in timing.items())
    note = (f"95% intervals: the percentile bootstrap ({BOOTSTRAP_RESAMPLES} resamples, seeded) "
            "for means, Wilson's score interval for rates; n: the episodes where the metric is "
            "defined.")
    text = "\n".join([*tables, "### side by side (mean [95% CI])", "",
                      markdown_comparison(rows, interval=INTERVAL), note, "",
                      "Timing (one process, one thread):", times, ""])
    written.append(out / "summary.md")
    written[-1].write_text(text)
    flat = [row for r in rows.values() for row in r]
    written.append(write_csv(out / "episodes.csv", flat))
    written.append(out / "episodes.json")
    written[-1].write_text(json.dumps(_json_safe(
        {"meta": {**(meta or {}), "episodes": n, "controllers": list(records),
                  "timing": timing, "intervals": note}, "episodes": flat}),
        indent=1, allow_nan=False))
    written.append(distributions_figure(rows, [(m.key, m.label) for m in TABLE if not m.rate],
                                        out / "distributions.png"))
    for name, recs in records.items():
        picked = worst_episodes(rows[name], worst)
        titles = [f"episode {i} (scenario {scenarios[i].seed}, {rows[name][i]['n_people']} "
                  f"people, {scenarios[i].goal_kind} goal): {recs[i].outcome}, min edge "
                  f"{rows[name][i]['min_distance_people_m']:.2f} m" for i in picked]
        written.append(episodes_figure([scenarios[i].world for i in picked],
                                       [recs[i] for i in picked], titles,
                                       out / f"worst_{name}.png"))
    labels = [f"{lo}-{hi}" for lo, hi in PEOPLE_BINS]
    written.append(rate_by_bins_figure({k: success_by_people(r) for k, r in rows.items()},
                                       labels, out / "success_vs_people.png",
                                       "people in the room", "success rate (95% Wilson)"))
    return written


# -- the command line ---------------------------------------------------------------------------
def _env_config(base: EnvConfig | None, max_steps: int | None) -> EnvConfig:
    """``base`` (default the package's env.yaml) with the time limit ``max_steps`` if given."""
    cfg = base if base is not None else load_env_config()
    if max_steps is not None:
        cfg = dataclasses.replace(cfg, termination=dataclasses.replace(cfg.termination,
                                                                       max_steps=max_steps))
    return cfg


def campaign_parser() -> argparse.ArgumentParser:
    """The command line of ``campaign.py`` (scripts/eval.py adds its full-stack options)."""
    parser = argparse.ArgumentParser(
        prog="./spring eval", description="Social-navigation campaign: each controller on the "
        "same seeded episodes of the waiting-room family, sim-direct (no ROS); writes a results "
        "folder (tables with 95% intervals, per-episode CSV and JSON, figures).")
    parser.add_argument("--controller", choices=(*CONTROLLERS, "all"), default="all",
                        help="which controller(s) to run (default all)")
    parser.add_argument("--episodes", type=int, default=DEFAULT_EPISODES,
                        help=f"how many episodes (default {DEFAULT_EPISODES})")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED,
                        help="episode i is scenario SEED + i, its simulation seeded SEED + i "
                        f"(default {DEFAULT_SEED})")
    parser.add_argument("--out", type=Path, default=Path("eval_results"),
                        help="the results folder (default ./eval_results)")
    parser.add_argument("--policy", type=Path, default=None,
                        help="the rl controller's policy .zip (default the shipped one)")
    parser.add_argument("--max-steps", type=int, default=None,
                        help="the time limit in env steps of 0.2 s (default the env config's, "
                        "300: 60 s)")
    parser.add_argument("--worst", type=int, default=6,
                        help="how many worst episodes to draw per controller (default 6)")
    return parser


def campaign_main(argv: Sequence[str] | None = None) -> int:
    """``campaign.py [--controller mpc|rl|all] [--episodes N] [--seed S] [--out DIR] ...``."""
    parser = campaign_parser()
    return run_campaign(parser, parser.parse_args(argv))


def run_campaign(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    """The sim-direct campaign of ``args`` (`campaign_parser`'s); a bad value exits through
    ``parser.error``."""
    if args.episodes < 1:
        parser.error(f"--episodes {args.episodes}: need at least 1")
    if args.max_steps is not None and args.max_steps < 1:
        parser.error(f"--max-steps {args.max_steps}: need at least 1")
    if args.worst < 0:
        parser.error(f"--worst {args.worst}: need 0 or more")
    names = CONTROLLERS if args.controller == "all" else (args.controller,)
    policy = None
    if "rl" in names:
        from rl_nav.policy import DEFAULT_POLICY  # noqa: PLC0415 - torch and SB3 only for rl

        args.policy = args.policy or Path(DEFAULT_POLICY)
        policy = load_policy(parser, args.policy)
    # one env for both: the policy's own config (its observation) when it runs, else env.yaml
    cfg = _env_config(policy.env_config if policy else None, args.max_steps)
    env = SocialNavEnv(action=policy.action_kind if policy else "discrete", config=cfg)
    runners: dict[str, Runner] = {}
    if "mpc" in names:
        runners["mpc"] = MpcRunner(env).run
    if policy is not None:  # as deployed: inside the Navigator, as the RL Navigate server
        nav = shipped_nav_config()
        bounds = RobotBounds.from_robot(env.limits, env.model.base_radius_m)
        controller = RLController(policy, bounds, final_gain_per_s=nav.modes.rotate_gain)
        runners["rl"] = MpcRunner(env, nav, name="rl", controller=controller).run
    t0 = time.monotonic()
    scenarios = campaign_scenarios(args.episodes, args.seed, env.robot_radius_m)
    log(f"{args.episodes} scenarios drawn ({time.monotonic() - t0:.1f} s); running "
        f"{', '.join(runners)}")
    records, spent = run_episodes(runners, scenarios, args.seed)
    meta = {"command": "./spring eval", "controller": args.controller, "seed": args.seed,
            "policy": str(args.policy) if policy else None,
            "max_steps": cfg.termination.max_steps, "period_s": cfg.control.period_s}
    files = write_results(args.out, scenarios, records, spent, meta, args.worst)
    print((args.out / "summary.md").read_text())
    log(f"wrote {', '.join(f.name for f in files)} in {args.out} "
        f"({time.monotonic() - t0:.0f} s)")
    return 0
