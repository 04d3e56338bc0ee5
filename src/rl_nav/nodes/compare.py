#!/usr/bin/env python3
"""The social MPC (its Navigator, sim-direct) against a trained policy on the same seeded
episodes of the standard evaluation set (no ROS master).

    rosrun rl_nav compare.py [--episodes N] [--policy P.zip] [--seed S] [--out DIR]

Prints a markdown table per controller and both side by side; writes compare.csv, compare.md
and compare.png (one episode of both over the map, the metric distributions) in DIR. The
default policy is the shipped one. Everything is in rl_nav.evaluation."""

import sys

from rl_nav.evaluation import compare_main

if __name__ == "__main__":
    sys.exit(compare_main())
