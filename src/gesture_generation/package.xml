<?xml version="1.0"?>
<package format="2">
  <name>gesture_generation</name>
  <version>0.1.0</version>
  <description>ARI's gesture library and the gesture action server (iconic gestures; co-speech gestures later).</description>
  <maintainer email="team@spring-nvb.invalid">SPRING NVB team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>spring_nvb_msgs</exec_depend>
  <depend>spring_common</depend>
  <test_depend>rostest</test_depend>
</package>
