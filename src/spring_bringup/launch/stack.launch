<!-- The full SPRING non-verbal behaviour stack on the fake ARI.
     roslaunch spring_bringup stack.launch world:=waiting_room
     Each behaviour package adds one include line below. -->
<launch>
  <arg name="world" default="waiting_room" doc="world file name in spring_bringup/worlds (without .yaml)"/>

  <!-- the robot and its perception -->
  <include file="$(find spring_bringup)/launch/fake_ari.launch">
    <arg name="world" value="$(arg world)"/>
  </include>

  <!-- behaviour generation and management -->
  <include file="$(find social_mpc_nav)/launch/social_mpc.launch"/>
  <include file="$(find gaze_control)/launch/gaze.launch"/>
  <include file="$(find gesture_generation)/launch/gesture.launch"/>
  <include file="$(find interaction_manager)/launch/interaction_manager.launch"/>
  <include file="$(find interaction_manager)/launch/monitor.launch"/>
</launch>
