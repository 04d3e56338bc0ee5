# Who may command each part of the robot, highest priority first; loaded as /robot/ownership/*.
# A node commands a part only while no role listed before its own claims that part on the
# latched /robot/claims (spring_nvb_msgs/PartClaim); it yields at once and takes the part back
# when the claim ends. The top-level README's ownership table says the same in words.
claims_topic: /robot/claims          # latched topic of the claims (default /robot/claims)
handover_timeout_s: 1.0              # how long a claimant waits for the roles below it to yield (s), default 1.0
claim_expiry_s: 3.0                  # a claim holding parts is renewed every second; one not renewed for
                                     # this long is dropped (its node died), default 3.0
parts:
  head: [gesture, look_at, gaze_manager]       # /head_controller/command
  eyes: [gesture, look_at, gaze_manager]       # /robot_face/look_at
  arm_left: [gesture]                          # /arm_left_controller/command
  arm_right: [gesture]                         # /arm_right_controller/command
  base: [navigation]                           # nav_vel
