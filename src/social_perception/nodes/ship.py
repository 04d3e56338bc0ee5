#!/usr/bin/env python3
"""Ship a run's checkpoint as models/MODEL.pt, its card with a check the tests can redo (README).

    rosrun social_perception ship.py --model willingness --run runs/willingness/checkpoint.pt \
        --data data/perception
    rosrun social_perception ship.py --model willingness --rescore "why the scenes changed"
"""

import argparse
import sys

import torch
from social_perception.dataset import TASKS
from social_perception.shipping import rescore, ship


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", required=True, choices=TASKS)
    parser.add_argument("--run", help="the run's checkpoint.pt")
    parser.add_argument("--data", help="the make_dataset.py folder it trained on")
    parser.add_argument("--out", default=None, help="default: the package's models/MODEL.pt")
    parser.add_argument("--rescore", metavar="WHY", help="score the shipped card's check again "
                        "on its scenes as rendered now (the simulation changed), saying why")
    args = parser.parse_args(argv)
    if args.rescore is None and not (args.run and args.data):
        parser.error("--run and --data are needed to ship (or --rescore WHY)")
    torch.set_num_threads(1)
    try:
        path = (rescore(args.model, args.rescore, args.out) if args.rescore is not None
                else ship(args.model, args.run, args.data, args.out))
    except (ValueError, FileNotFoundError, KeyError) as err:
        print(f"ship.py: {err}", file=sys.stderr)
        return 2
    print(f"shipped: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
