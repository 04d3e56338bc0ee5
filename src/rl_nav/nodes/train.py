#!/usr/bin/env python3
"""Train a navigation agent on SpringSocialNav-v0 (see rl_nav's README, "Training").

    rosrun rl_nav train.py --algo d3qn --steps 300000 --seed 0 --envs 2 --out runs/d3qn
    rosrun rl_nav train.py --algo d3qn --steps 100000 --resume runs/d3qn/policy.zip --out runs/d3qn2
"""

import argparse
import sys

import yaml
from rl_nav.agents import ALGORITHMS
from rl_nav.training import load_train_config, train


def key_values(pairs):
    """``key=value`` strings -> a dict (values parsed as YAML: numbers, lists, booleans)."""
    out = {}
    for pair in pairs or ():
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise argparse.ArgumentTypeError(f"expected key=value, got {pair!r}")
        out[key] = yaml.safe_load(value)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algo", required=True, choices=sorted(ALGORITHMS))
    parser.add_argument("--steps", type=int, required=True, help="environment steps in all")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--envs", type=int, default=1, help="environments (processes if > 1)")
    parser.add_argument("--out", default=None, help="run folder (default runs/ALGO_sSEED)")
    parser.add_argument("--env-config", default=None, help="env.yaml (default the package's)")
    parser.add_argument("--train-config", default=None, help="train.yaml (default the package's)")
    parser.add_argument("--set", action="append", metavar="KEY=VALUE",
                        help="override a hyperparameter of the algorithm (repeatable)")
    parser.add_argument("--scenario", action="append", metavar="KEY=VALUE",
                        help="override a scenario setting (repeatable)")
    parser.add_argument("--resume", default=None, help="a checkpoint .zip to continue from")
    parser.add_argument("--threads", type=int, default=1, help="the learner's torch threads")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    out = args.out or f"runs/{args.algo}_s{args.seed}"
    try:
        policy = train(args.algo, args.steps, args.seed, out, n_envs=args.envs,
                       env_config=args.env_config,
                       train_config=load_train_config(args.train_config),
                       overrides=key_values(args.set),
                       scenario_overrides=key_values(args.scenario),
                       resume=args.resume, progress_bar=not args.no_progress,
                       torch_threads=args.threads)
    except (ValueError, FileNotFoundError, argparse.ArgumentTypeError) as err:
        print(f"train.py: {err}", file=sys.stderr)
        return 2
    print(f"policy: {policy}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] if len(sys.argv) > 1 else None))
