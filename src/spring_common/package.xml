<?xml version="1.0"?>
<package format="2">
  <name>spring_common</name>
  <version>0.1.0</version>
  <description>Shared Python library of the workspace: robot model from the robot description, validated configuration, ROS4HRI people listener, test helpers.</description>
  <maintainer email="team@spring-nvb.invalid">SPRING NVB team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>spring_nvb_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <test_depend>rostest</test_depend>
</package>
