# Parameters of the gesture server (node gesture_server, private namespace). Units in the names.
motions_param: /play_motion/motions   # where motions are read, per goal (play_motion's place); default /play_motion/motions
# the trajectory controllers (their joints, the part each moves) are the robot's: /robot/controllers
# (spring_bringup/config/robot/controllers.yaml)
busy_policy: preempt                  # a goal while another plays: preempt (default) it, or reject (CONTROLLER_BUSY)
idle_motions: "alive_*"               # idle motions (fnmatch pattern on the name): one playing or waiting gives way at
                                      # once to a requested (non-idle) gesture, under either busy_policy; default "alive_*"
rest_motion: rest                     # motion played on cancel to bring the arms back; default rest
approach_speed_radps: 0.5             # speed of the approach from the current state to a first point at t=0 (rad/s); default 0.5 (play_motion's)
approach_min_s: 0.5                   # shortest approach (s); default 0.5
goal_tolerance_rad: 0.05              # every joint within this of the last point = goal reached (rad); default 0.05
path_tolerance_rad: 0.6               # abort with GOAL_NOT_REACHED if a joint is further off the trajectory (rad); 0 = off; default 0.6
goal_time_tolerance_s: 1.5            # time after the trajectory's end to reach the goal (s); default 1.5
takeup_rad: 0.05                      # joints of a controller still within a tenth of this of their start when the plan has moved
                                      # them this much: the trajectory did not reach it (a topic is fire-and-forget), the motion
                                      # is sent again from where the joints are, once per goal (rad); 0 = off; default 0.05
joint_state_timeout_s: 0.5            # a joint not on /joint_states for longer is stale: the goal aborts (s); default 0.5
joint_state_wait_s: 2.0               # a goal waits this long for a first (or fresh) /joint_states before it aborts (s); default 2.0
controller_wait_s: 5.0                # before a motion's trajectories, wait this long at most for every node subscribed to
                                      # the controllers' command topics to be connected (a trajectory sent before is lost;
                                      # rospy's missed subscriptions are repaired within 4 s); none subscribed: OTHER_ERROR (s); default 5
rate_hz: 20.0                         # tracking and feedback rate (Hz); default 20
tf_timeout_s: 0.5                     # wait for a target's transform, or for a person to be fresh (s); default 0.5
person_stale_s: 1.0                   # a person whose person_<id> frame is older is stale: INVALID_GOAL (s); default 1.0
face_height:                          # a person is aimed at their face: this height above their ground position (m)
  standing_m: 1.6                     # default 1.6 (as the LookAt server's face_height)
  sitting_m: 1.2                      # default 1.2
  other_m: 1.4                        # crouching, unknown posture; default 1.4
pointing:                             # pointing motions -> the link that points (the line from the shoulder to it)
  point_right: hand_right_link
  point_left: hand_left_link
point_hold_s: 2.0                     # how long a pointing gesture with a target holds (s); default 2.0
point_speed_radps: 0.8                # speed of the return from an aimed pointing pose (rad/s); default 0.8
look_at_topic: /robot_face/look_at    # the eyes look at a gesture's target here; default /robot_face/look_at
