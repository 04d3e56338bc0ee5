<!-- Social MPC navigation: the /behaviour/navigate action server, nav_vel and the /slam/* maps.
     Needs /robot_description, /mobile_base_controller/*, /robot/frames, TF map -> base_footprint,
     /map, /slam/grid_map and ROS4HRI people (fake ARI or robot).
     roslaunch social_mpc_nav social_mpc.launch [config:=/path/to/social_mpc.yaml] -->
<launch>
  <arg name="config" default="$(find social_mpc_nav)/config/social_mpc.yaml"
       doc="the node's parameters (private namespace)"/>
  <node pkg="social_mpc_nav" type="social_mpc.py" name="social_mpc" output="screen">
    <rosparam command="load" file="$(arg config)"/>
  </node>
</launch>
