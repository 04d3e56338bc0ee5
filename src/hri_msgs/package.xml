<?xml version="1.0"?>
<package format="2">
  <name>hri_msgs</name>
  <version>0.9.0</version>
  <description>A wire-compatible subset of ROS4HRI's hri_msgs 0.9.0 (REP-155): same type names and md5sums, so that a real ROS4HRI perception stack can feed this system.</description>
  <maintainer email="team@spring-nvb.invalid">SPRING NVB team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
