<?xml version="1.0"?>
<package format="2">
  <name>rl_nav</name>
  <version>0.1.0</version>
  <description>Reinforcement-learning navigation controller (an alternative to the social MPC).</description>
  <maintainer email="team@spring-nvb.invalid">SPRING NVB team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <depend>spring_common</depend>
  <exec_depend>ari_fake_robot</exec_depend>
  <exec_depend>social_mpc_nav</exec_depend>
  <test_depend>rostest</test_depend>
</package>
