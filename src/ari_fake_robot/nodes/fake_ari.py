#!/usr/bin/env python3
"""The fake ARI: base, joints, eyes, maps and simulated people (see ari_fake_robot/README.md)."""

from ari_fake_robot.ros_fake_ari import main

if __name__ == "__main__":
    main()
