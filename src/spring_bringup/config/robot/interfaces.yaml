# What the behaviour stack needs from the robot (the real ARI or the fake one), checked by
# `rosrun spring_bringup check_robot.py` (rules in spring_common.robot_check, which validates this
# file and stops naming a bad field). Frame names come from frames.yaml (or /robot/frames), joint
# names and limits from the reference description below: neither is repeated here. Message md5sums
# are those of this workspace's message definitions (`rosmsg md5 TYPE`).
# Entry fields: `required` (default true): a problem with an optional entry is a warning, not a
# failure; `advice`: what to do when it is missing or wrong, printed with the table.

wait:
  tf_s: 3.0             # how long the check listens to /tf and /tf_static at most before judging frames (s), default 3
  md5_s: 3.0            # how long it waits at most for the robot publishers' connection headers (s), default 3

topics:
  # `robot: publishes` -- a node other than the stack's publishes it (the stack reads it);
  # `robot: subscribes` -- a node of the robot listens to it (the stack commands through it).
  # A `{id}` in the name stands for every id seen on the master (ROS4HRI per-person topics);
  # none seen is a warning: nobody is tracked yet.
  - name: /joint_states                      # head and arm positions (gaze, gestures)
    type: sensor_msgs/JointState
    robot: publishes
    advice: start the robot's joint_state_controller (PAL's bringup does)
  - name: /map                               # static map: navigation's global path, the monitor
    type: nav_msgs/OccupancyGrid
    robot: publishes
    advice: start a map_server with the site's map (PAL's map_server or `rosrun map_server map_server MAP.yaml`)
  - name: /slam/grid_map                     # robot-centric obstacle grid: navigation's local costs
    type: nav_msgs/OccupancyGrid
    robot: publishes
    advice: start the robot's local grid (PAL's slam/grid_map) or remap the robot's local costmap to /slam/grid_map
  - name: nav_vel                            # the base's velocity command (twist_mux input, priority 10)
    type: geometry_msgs/Twist
    robot: subscribes
    advice: start twist_mux with a nav_vel input (PAL's ARI bringup has it)
  - name: /head_controller/command           # head pan/tilt trajectories (gaze, nods)
    type: trajectory_msgs/JointTrajectory
    robot: subscribes
    advice: start head_controller (joint_trajectory_controller over head_1_joint, head_2_joint)
  - name: /arm_left_controller/command       # left arm trajectories (gestures)
    type: trajectory_msgs/JointTrajectory
    robot: subscribes
    advice: start arm_left_controller (joint_trajectory_controller over arm_left_1..5_joint)
  - name: /arm_right_controller/command      # right arm trajectories (gestures)
    type: trajectory_msgs/JointTrajectory
    robot: subscribes
    advice: start arm_right_controller (joint_trajectory_controller over arm_right_1..5_joint)
  - name: /robot_face/look_at                # where the eyes look
    type: geometry_msgs/PointStamped
    robot: subscribes
    advice: start the robot's face (eyes) node, which follows /robot_face/look_at
  - name: /humans/persons/tracked            # ROS4HRI: the tracked persons' ids
    type: hri_msgs/IdsList
    robot: publishes
    advice: start the ROS4HRI pipeline (hri_person_manager) built against hri_msgs 0.9.0
  - name: /humans/interactions/groups        # ROS4HRI: groups of people
    type: hri_msgs/Group
    robot: publishes
    advice: start a ROS4HRI group detector publishing /humans/interactions/groups
  - name: /humans/persons/{id}/body_id       # ROS4HRI: a person's body (posture)
    type: std_msgs/String
    robot: publishes
    advice: hri_person_manager publishes it per tracked person
  - name: /humans/persons/{id}/voice_id      # ROS4HRI: a person's voice (speech)
    type: std_msgs/String
    robot: publishes
    advice: hri_person_manager publishes it per tracked person
  - name: /humans/persons/{id}/location_confidence   # ROS4HRI: how sure the position is
    type: std_msgs/Float32
    robot: publishes
    required: false
    advice: hri_person_manager publishes it per tracked person (without it the stack assumes 1)
  - name: /humans/bodies/{id}/posture        # ROS4HRI: standing or sitting (approach poses)
    type: hri_msgs/BodyPosture
    robot: publishes
    required: false
    advice: start a body posture estimator (without it people count as standing)
  - name: /humans/voices/{id}/speech         # ROS4HRI: what people say (dialogue)
    type: hri_msgs/LiveSpeech
    robot: publishes
    advice: start the robot's speech recognition publishing per voice (ROS4HRI hri_msgs/LiveSpeech)
  - name: /humans/voices/{id}/is_speaking    # ROS4HRI: who speaks now (gaze at speakers, the addressee network)
    type: std_msgs/Bool
    robot: publishes
    required: false
    advice: start the robot's voice activity detection publishing per voice (without it nobody counts as speaking; the learned addressee node has no speaker to run on)
  # The head camera and ROS4HRI's 2-D perception: only social_perception's learned perception
  # nodes (willingness, engagement, addressee) read them. Off in the default stack (the fake
  # ARI's camera/enabled is false unless camera:=true or perception:=true): warnings there.
  # /humans/faces/{id}/cropped is not listed: the networks cut their own face crops.
  - name: /head_front_camera/color/image_raw # the head camera's image (learned perception)
    type: sensor_msgs/Image
    robot: publishes
    required: false
    advice: on a real ARI start the head camera driver (PAL's ARI publishes it under head_front_camera/color); here `./spring launch camera:=true` or `perception:=true`; only social_perception's learned perception nodes need it
  - name: /head_front_camera/color/camera_info  # its pinhole model (learned perception)
    type: sensor_msgs/CameraInfo
    robot: publishes
    required: false
    advice: on a real ARI start the head camera driver (PAL's ARI publishes it under head_front_camera/color); here `./spring launch camera:=true` or `perception:=true`; only social_perception's learned perception nodes need it
  - name: /humans/bodies/{id}/roi            # ROS4HRI: a body's box on the image (learned perception)
    type: hri_msgs/NormalizedRegionOfInterest2D
    robot: publishes
    required: false
    advice: on a real ARI start the head camera and a ROS4HRI body detector (hri_msgs >= 0.8 NormalizedRegionOfInterest2D); here `./spring launch camera:=true` or `perception:=true`; only social_perception's learned perception nodes need it
  - name: /humans/bodies/{id}/skeleton2d     # ROS4HRI: a body's 2-D keypoints (learned addressee)
    type: hri_msgs/Skeleton2D
    robot: publishes
    required: false
    advice: on a real ARI start the head camera and a ROS4HRI 2-D skeleton estimator; here `./spring launch camera:=true` or `perception:=true`; only social_perception's learned perception nodes need it
  - name: /humans/faces/{id}/roi             # ROS4HRI: a face's box on the image (learned addressee)
    type: hri_msgs/NormalizedRegionOfInterest2D
    robot: publishes
    required: false
    advice: on a real ARI start the head camera and a ROS4HRI face detector; here `./spring launch camera:=true` or `perception:=true`; only social_perception's learned perception nodes need it

frames:
  # keys of frames.yaml; each must be in the TF tree, connected to the map frame
  - key: map
    advice: start localisation (PAL's amcl or slam) publishing map -> odom
  - key: odom
    advice: start the base controller's odometry TF (mobile_base_controller enable_odom_tf)
  - key: base
    advice: the base controller publishes odom -> base_footprint
  - key: head_pan
    advice: start robot_state_publisher with the robot's description and /joint_states
  - key: head_tilt
    advice: start robot_state_publisher with the robot's description and /joint_states
  - key: camera
    advice: the description must have the head camera link; frames.yaml names it
  - key: eyes
    advice: the description must have the link between the eyes (gaze origin); frames.yaml names it
  - key: camera_optical
    advice: the description must have the head camera's optical frame (z forward, x right, y down; PAL's ari_description names it head_front_camera_color_optical_frame), the camera images' frame_id; frames.yaml names it; only social_perception's learned perception nodes need it
    required: false
  - key: gaze_target
    advice: the eyes node publishes it; without it gaze shows no target on the monitor
    required: false

chain: [map, odom, base]   # REP-105: each frame (keys of frames.yaml) is the TF parent side of the next

description:
  param: /robot_description          # where the robot's URDF is
  reference: urdf/ari.urdf           # the stack's ARI (in spring_bringup): every movable joint of it must be in the robot's
  limit_tolerance: 0.01              # a joint limit differing more than this (rad or m) is a warning (the stack clamps to the robot's), default 0.01
  geometry: [wheel_radius_m, wheel_separation_m, base_radius_m]   # what the stack derives from the URDF (spring_common.robot_model.RobotModel)
  advice: start the robot's bringup, which loads /robot_description (PAL's ari_description)

base_limits:
  param: /mobile_base_controller     # the base's limits and command timeout (spring_common.robot_model.BaseLimits)
  advice: the robot's mobile_base_controller configuration sets them; else load spring_bringup/config/robot/base.yaml there
