#!/usr/bin/env python3
"""Social-navigation metrics of a trained policy on the standard evaluation set (no ROS master).

    rosrun rl_nav evaluate.py POLICY.zip [--episodes N] [--seed S] [--out DIR]

Prints the markdown table (mean and 95% CI per metric), writes evaluate_<policy>.csv (one row
per episode) and evaluate_<policy>.md in DIR. Everything is in rl_nav.evaluation."""

import sys

from rl_nav.evaluation import evaluate_main

if __name__ == "__main__":
    sys.exit(evaluate_main())
