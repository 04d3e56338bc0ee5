#!/usr/bin/env python3
"""The gesture action server (/behaviour/gesture) and its play_motion alias (/play_motion)."""

import rospy
import tf2_ros
from gesture_generation.ros_server import GestureServer
from spring_common.ros_node import init_node
from spring_common.ros_ownership import PartClaims
from spring_common.ros_people import PeopleListener
from spring_common.ros_robot import load_controllers, load_frames, load_robot_model

from gesture_generation.config import GestureConfig


def main() -> None:
    init_node("gesture_server")
    config = GestureConfig.from_params(rospy.get_param("~", {}))
    frames = load_frames()
    tf_buffer = tf2_ros.Buffer()
    tf2_ros.TransformListener(tf_buffer)
    people = PeopleListener(
        tf_buffer,
        reference_frame=rospy.get_param("/humans/reference_frame", frames.map),
        stale_after_s=config.person_stale_s,
    )
    claims = PartClaims("gesture")  # /robot/ownership (spring_bringup robot.launch)
    server = GestureServer(config, load_robot_model(), frames, claims, people, tf_buffer,
                           load_controllers())
    server.check_library()
    server.start()
    rospy.loginfo("gesture: /behaviour/gesture and /play_motion ready")
    rospy.spin()


if __name__ == "__main__":
    main()
