<?xml version="1.0"?>
<package format="2">
  <name>spring_bringup</name>
  <version>0.1.0</version>
  <description>Launch files, shared configuration (robot description, base limits, frames) and worlds of the SPRING non-verbal behaviour stack.</description>
  <maintainer email="team@spring-nvb.invalid">SPRING NVB team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>ari_fake_robot</exec_depend>
  <depend>spring_common</depend>
  <test_depend>rostest</test_depend>
</package>
