<!-- Gaze: the /behaviour/look_at action server and the eyes-then-head gaze manager.
     Needs /robot_description, /robot/frames, /joint_states, TF and ROS4HRI people (fake ARI or robot).
     One controller owns /head_controller/command at a time: the manager yields while a LookAt goal
     runs (latched /gaze_control/look_at_active). -->
<launch>
  <arg name="look_at_config" default="$(find gaze_control)/config/look_at.yaml"/>
  <arg name="gaze_manager_config" default="$(find gaze_control)/config/gaze_manager.yaml"/>
  <arg name="gaze_manager" default="true" doc="start the eyes-then-head gaze manager"/>
  <node pkg="gaze_control" type="look_at_server.py" name="look_at_server" output="screen">
    <rosparam command="load" file="$(arg look_at_config)"/>
  </node>
  <node if="$(arg gaze_manager)" pkg="gaze_control" type="gaze_manager.py" name="gaze_manager"
        output="screen">
    <rosparam command="load" file="$(arg gaze_manager_config)"/>
  </node>
</launch>
