<?xml version="1.0"?>
<package format="2">
  <name>spring_nvb_msgs</name>
  <version>0.1.0</version>
  <description>Interfaces of the SPRING non-verbal behaviour system: the Navigate, LookAt and Gesture actions (the fixed contract) and the messages of the behaviour manager.</description>
  <maintainer email="team@spring-nvb.invalid">SPRING NVB team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
