#!/usr/bin/env python3
"""The social state analyzer node: ROS4HRI people -> SocialState and engagement (see README.md)."""

import rospy
from interaction_manager.ros_social import SocialNodeConfig, SocialStateNode
from interaction_manager.social import SocialParams
from spring_common.ros_node import init_node

if __name__ == "__main__":
    init_node("social_state")
    params = rospy.get_param("~")
    analyzer = SocialParams.from_dict(params.pop("analyzer", {}))
    SocialStateNode(SocialNodeConfig(**params), analyzer)
    rospy.spin()
