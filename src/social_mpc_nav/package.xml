<?xml version="1.0"?>
<package format="2">
  <name>social_mpc_nav</name>
  <version>0.1.0</version>
  <description>Human-aware navigation: social cost maps, approach poses, global path, social MPC and the Navigate action server.</description>
  <maintainer email="team@spring-nvb.invalid">SPRING NVB team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>spring_nvb_msgs</exec_depend>
  <exec_depend>hri_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <depend>spring_common</depend>
  <test_depend>rostest</test_depend>
  <test_depend>spring_bringup</test_depend>
  <test_depend>ari_fake_robot</test_depend>
</package>
