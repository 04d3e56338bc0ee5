#!/usr/bin/env python3
"""The /behaviour/look_at action server (spring_nvb_msgs/LookAt).
Parameters: config/look_at.yaml."""

import rospy
import tf2_ros
from gaze_control.geometry import HeadKinematics
from gaze_control.ros_look_at import LookAtServer
from spring_common.ros_node import init_node
from spring_common.ros_people import PeopleListener
from spring_common.ros_robot import load_frames, load_robot_model

from gaze_control.config import LookAtServerConfig


def main() -> None:
    init_node("look_at_server")
    config = LookAtServerConfig.from_params(rospy.get_param("~", {}))
    frames = load_frames()
    kin = HeadKinematics.from_links(load_robot_model(), frames.base, frames.head_pan,
                                    frames.head_tilt, frames.eyes)
    tf_buffer = tf2_ros.Buffer()
    tf2_ros.TransformListener(tf_buffer)
    people = PeopleListener(tf_buffer, reference_frame=rospy.get_param("/humans/reference_frame",
                                                                       frames.map))
    LookAtServer(config, kin, frames, tf_buffer, people)
    rospy.spin()


if __name__ == "__main__":
    main()
