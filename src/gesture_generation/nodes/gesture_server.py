#!/usr/bin/env python3
"""The gesture action server (/behaviour/gesture) and its play_motion alias (/play_motion)."""

import rospy
from gesture_generation.ros_server import GestureServer
from spring_common.ros_robot import load_frames, load_robot_model

from gesture_generation.config import GestureConfig


def main() -> None:
    rospy.init_node("gesture_server")
    config = GestureConfig.from_params(rospy.get_param("~", {}))
    server = GestureServer(config, load_robot_model(), load_frames())
    server.check_library()
    server.start()
    rospy.loginfo("gesture: /behaviour/gesture and /play_motion ready")
    rospy.spin()


if __name__ == "__main__":
    main()
