#!/usr/bin/env python3
"""The eyes-then-head gaze manager: /look_at -> /robot_face/look_at, then the head follows.
Parameters: config/gaze_manager.yaml."""

import rospy
import tf2_ros
from gaze_control.geometry import HeadKinematics
from gaze_control.ros_gaze_manager import GazeManagerNode
from spring_common.ros_node import init_node
from spring_common.ros_robot import load_frames, load_robot_model

from gaze_control.config import GazeManagerNodeConfig


def main() -> None:
    init_node("gaze_manager")
    config = GazeManagerNodeConfig.from_params(rospy.get_param("~", {}))
    frames = load_frames()
    kin = HeadKinematics.from_links(load_robot_model(), frames.base, frames.head_pan,
                                    frames.head_tilt, frames.eyes)
    tf_buffer = tf2_ros.Buffer()
    tf2_ros.TransformListener(tf_buffer)
    GazeManagerNode(config, kin, frames, tf_buffer)
    rospy.spin()


if __name__ == "__main__":
    main()
