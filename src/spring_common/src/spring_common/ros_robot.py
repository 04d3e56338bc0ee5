"""Read the robot's constants from the parameter server (the ROS side of robot_model)."""

from __future__ import annotations

import rospy

from spring_common.robot_model import (
    BaseLimits,
    Frames,
    RobotModel,
    TrajectoryController,
    controllers_from_params,
)


def load_robot_model(param: str = "/robot_description") -> RobotModel:
    """The robot description, waiting briefly for it so that nodes may start in any order."""
    deadline = rospy.Time.now() + rospy.Duration(10.0)
    while not rospy.has_param(param):
        if rospy.is_shutdown() or rospy.Time.now() > deadline:
            raise RuntimeError(f"no robot description at {param}: "
                               "start spring_bringup's robot.launch")
        rospy.sleep(0.1)
    return RobotModel.from_urdf(rospy.get_param(param))


def load_base_limits(namespace: str = "/mobile_base_controller") -> BaseLimits:
    return BaseLimits.from_params(rospy.get_param(namespace, {}))


def load_frames(namespace: str = "/robot/frames") -> Frames:
    return Frames.from_params(rospy.get_param(namespace, {}))


def load_controllers(namespace: str = "/robot/controllers") -> dict[str, TrajectoryController]:
    """The joint trajectory controllers (``config/robot/controllers.yaml``, robot.launch loads
    it); their defaults where the parameter is not set."""
    return controllers_from_params(rospy.get_param(namespace, {}))
