<!-- The learned social perception: the willingness, engagement and addressee nodes on the head
     camera and ROS4HRI's 2-D topics, and the learned estimators' settings for the manager.
     roslaunch social_perception perception.launch
     roslaunch social_perception perception.launch addressee:=false engagement_checkpoint:=/tmp/run/checkpoint.pt
     Needs a camera (the fake ARI: fake_ari.launch camera:=true; stack.launch perception:=true does both). -->
<launch>
  <arg name="respawn" default="true" doc="start each node again (after 1 s) if it dies"/>
  <arg name="willingness" default="true" doc="start the willingness node"/>
  <arg name="engagement" default="true" doc="start the engagement node"/>
  <arg name="addressee" default="true" doc="start the addressee node"/>
  <arg name="models" default="$(find social_perception)/models" doc="the folder of the three checkpoints"/>
  <arg name="willingness_checkpoint" default="$(arg models)/willingness.pt"
       doc="the willingness network's checkpoint (train.py's checkpoint.pt)"/>
  <arg name="engagement_checkpoint" default="$(arg models)/engagement.pt"
       doc="the engagement network's checkpoint"/>
  <arg name="addressee_checkpoint" default="$(arg models)/addressee.pt"
       doc="the addressee network's checkpoint"/>
  <arg name="config" default="$(find social_perception)/config/perception.yaml" doc="the nodes' parameters"/>

  <!-- hri_ns and the *_topic names here are the nodes' too: they publish where the estimators read -->
  <rosparam command="load" ns="/social_perception/learned_estimators"
            file="$(find social_perception)/config/estimators.yaml"/>
  <node if="$(arg willingness)" pkg="social_perception" type="willingness_node.py" name="willingness_net"
        output="screen" respawn="$(arg respawn)" respawn_delay="1">
    <rosparam command="load" file="$(arg config)"/>
    <param name="checkpoint" value="$(arg willingness_checkpoint)"/>
  </node>
  <node if="$(arg engagement)" pkg="social_perception" type="engagement_node.py" name="engagement_net"
        output="screen" respawn="$(arg respawn)" respawn_delay="1">
    <rosparam command="load" file="$(arg config)"/>
    <param name="checkpoint" value="$(arg engagement_checkpoint)"/>
  </node>
  <node if="$(arg addressee)" pkg="social_perception" type="addressee_node.py" name="addressee_net"
        output="screen" respawn="$(arg respawn)" respawn_delay="1">
    <rosparam command="load" file="$(arg config)"/>
    <param name="checkpoint" value="$(arg addressee_checkpoint)"/>
  </node>
</launch>
