#!/usr/bin/env python3
"""The social MPC navigation node: /behaviour/navigate, nav_vel and the /slam/* maps.
Parameters: config/social_mpc.yaml (private); everything is in social_mpc_nav.ros_node."""

from social_mpc_nav.ros_node import main

if __name__ == "__main__":
    main()
