<!-- The fake ARI in a world: robot description and link frames, then the fake_ari node
     (base, joints, eyes, maps, simulated people per ROS4HRI).
     roslaunch spring_bringup fake_ari.launch world:=empty_room
     roslaunch spring_bringup fake_ari.launch world_file:=/path/to/my_world.yaml
     roslaunch spring_bringup fake_ari.launch camera:=true   (the head camera's image, ROS4HRI 2-D)
     The world file's path is also set as /world_file, for nodes that need the named places. -->
<launch>
  <arg name="world" default="waiting_room" doc="world in spring_bringup/worlds (name without .yaml)"/>
  <arg name="world_file" default="$(find spring_bringup)/worlds/$(arg world).yaml"
       doc="path of the world file (overrides world)"/>
  <arg name="config" default="$(find ari_fake_robot)/config/fake_ari.yaml"
       doc="the fake ARI's parameters"/>
  <arg name="people_config" default="$(find ari_fake_robot)/config/people.yaml"
       doc="people simulation, perception and ROS4HRI publishing parameters"/>
  <arg name="people_overrides" default=""
       doc="a parameter file loaded over people_config: only the values that differ (e.g. a test's wider camera)"/>
  <arg name="robot" default="true" doc="include robot.launch (false if already included)"/>
  <arg name="hold_timeline" default="false"
       doc="people wait and the world's timeline starts on a message on /fake_ari/start_timeline"/>

  <arg name="camera" default="false"
       doc="render the head camera: /head_front_camera/color/image_raw, camera_info, /humans/{faces,bodies}/ID/roi, skeleton2d, cropped"/>

  <include if="$(arg robot)" file="$(find spring_bringup)/launch/robot.launch"/>
  <param name="/world_file" value="$(arg world_file)"/>
  <node pkg="ari_fake_robot" type="fake_ari.py" name="fake_ari" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam command="load" ns="people" file="$(arg people_config)"/>
    <rosparam if="$(eval people_overrides != '')" command="load" ns="people" file="$(arg people_overrides)"/>
    <param name="world_file" value="$(arg world_file)"/>
    <param name="hold_timeline" value="$(arg hold_timeline)"/>
    <param name="camera/enabled" value="$(arg camera)"/>
  </node>
</launch>
