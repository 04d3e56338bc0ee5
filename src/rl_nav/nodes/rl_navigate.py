#!/usr/bin/env python3
"""The RL Navigate server: social_mpc_nav's /behaviour/navigate node with a trained policy as its
local controller (rl_nav.local_controller.RLController). Parameters: ~policy (a checkpoint .zip,
empty or unset: the shipped policies/default.zip) and social_mpc_nav's config/social_mpc.yaml."""

from rl_nav.local_controller import rl_controller
from social_mpc_nav.ros_node import serve
from spring_common.ros_node import init_node

if __name__ == "__main__":
    init_node("rl_navigate")
    serve(rl_controller)
