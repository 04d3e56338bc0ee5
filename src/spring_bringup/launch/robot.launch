<!-- ARI's description and constants on the parameter server, and the link frames.
     roslaunch spring_bringup robot.launch [description:=false]
     /robot_description: urdf/ari.urdf; /mobile_base_controller/*: config/robot/base.yaml;
     /robot/frames/*: config/robot/frames.yaml; /robot/ownership/*: config/robot/ownership.yaml
     (who may command each part); /robot/controllers/*: config/robot/controllers.yaml (the joint
     trajectory controllers, their joints and parts); robot_state_publisher turns /joint_states
     into TF for the links below base_footprint. With description:=false (a real ARI) only the
     stack's own configuration (frames, ownership, controllers) is loaded: the robot's bringup
     provides the description, the base controller's limits and robot_state_publisher. -->
<launch>
  <arg name="description" default="true"
       doc="load /robot_description and /mobile_base_controller and run robot_state_publisher
            (false: the robot provides them)"/>
  <group if="$(arg description)">
    <param name="/robot_description" textfile="$(find spring_bringup)/urdf/ari.urdf"/>
    <rosparam command="load" ns="/mobile_base_controller"
              file="$(find spring_bringup)/config/robot/base.yaml"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
      <param name="publish_frequency" value="50.0"/>
    </node>
  </group>
  <rosparam command="load" ns="/robot/frames" file="$(find spring_bringup)/config/robot/frames.yaml"/>
  <rosparam command="load" ns="/robot/ownership" file="$(find spring_bringup)/config/robot/ownership.yaml"/>
  <rosparam command="load" ns="/robot/controllers" file="$(find spring_bringup)/config/robot/controllers.yaml"/>
</launch>
