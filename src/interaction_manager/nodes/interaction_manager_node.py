#!/usr/bin/env python3
"""The interaction manager: Petri-net plans driving the behaviour servers (see README.md)."""

import rospy
from interaction_manager.ros_behaviours import BehaviourConfig
from interaction_manager.ros_manager import ManagerConfig, ManagerNode
from spring_common.ros_node import init_node

if __name__ == "__main__":
    init_node("interaction_manager")
    params = rospy.get_param("~")
    if not params.get("world_file"):
        params["world_file"] = rospy.get_param("/world_file", "")
    ManagerNode(ManagerConfig.from_params(params), BehaviourConfig(**params.get("behaviours", {})))
    rospy.spin()
