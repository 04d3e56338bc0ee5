# The robot's joint trajectory controllers, loaded as /robot/controllers/* and read by every node
# that moves or simulates joints (spring_common.robot_model.TrajectoryController). Each takes
# trajectories on /<name>/command for the robot description's movable joints whose names start
# with `joints`, and moves the part of /robot/ownership named by `part`.
head_controller: {joints: head_, part: head}                  # head_1_joint (pan), head_2_joint (tilt)
arm_left_controller: {joints: arm_left_, part: arm_left}      # arm_left_1..5_joint
arm_right_controller: {joints: arm_right_, part: arm_right}   # arm_right_1..5_joint
