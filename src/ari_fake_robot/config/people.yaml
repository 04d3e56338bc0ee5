# Simulated people of the fake ARI, their perception and their ROS4HRI publishing.
# Loaded under the fake ARI node's private namespace `~people`; read once into
# ari_fake_robot.people_params.PeopleConfig (a typo or bad value stops the node with its name).
# Units in the names; the values below are the defaults.
sim:                              # social force model (Helbing & Molnar 1995) and groups
  person_radius_m: 0.25           # body radius for collisions and repulsion (m)
  relaxation_time_s: 0.5          # tau: time to reach the desired velocity (s)
  max_speed_factor: 1.3           # speed cap, times the desired speed (>= 1)
  slowdown_radius_m: 0.5          # desired speed falls linearly to 0 inside this radius of the goal (m)
  goal_tolerance_m: 0.15          # a waypoint or group slot closer than this is reached (m)
  walkway_margin_m: 0.2           # that way keeps this much more than person_radius_m from obstacles where it can (m)
  person_repulsion_mps2: 4.0      # A: person-person repulsion strength (m/s^2)
  person_repulsion_range_m: 0.4   # B: range of that repulsion (m)
  pass_right_bias: 0.5            # sideways share of a head-on repulsion, to pass on the right (0 = none)
  anisotropy: 0.35                # lambda in [0, 1]: weight of people behind (1 = isotropic)
  group_repulsion_scale: 0.1      # repulsion between members of one group, times A, in [0, 1]
  obstacle_repulsion_mps2: 10.0   # walls and furniture: strength (m/s^2)
  obstacle_repulsion_range_m: 0.1 # ... and range (m); at 0.2 the middle of a 0.9 m doorway pushed a walker back
                                  # (3.7 m/s^2) harder than their drive from standstill (2 m/s^2): no one passed it
  robot_repulsion_mps2: 6.0       # the robot: strength (m/s^2)
  robot_repulsion_range_m: 0.4    # ... and range (m)
  interaction_range_m: 3.0        # forces from farther than this are ignored (m)
  waypoints_avoid: true           # waypoint walkers avoid others and the robot (false: walk straight)
  default_speed_mps: 1.0          # walking speed of a walk_to event without speed_mps (m/s)
  group_speed_mps: 0.6            # walking speed when gathering into an F-formation (m/s)
  group_spacing_m: 1.0            # arc length between neighbours of an F-formation (m)
  group_min_radius_m: 0.6         # smallest F-formation radius (m)
  turn_rate_rad_s: 3.0            # how fast people turn to a new heading (rad/s)
  speech_s_per_char: 0.07         # a `say` event keeps is_speaking true for len(text) * this (s) ...
  speech_min_s: 1.0               # ... and at least this long (s)
  grid_resolution_m: 0.05         # cell of the wall/furniture distance field (m)
perception:                       # what the head camera sees
  range_min_m: 0.3                # closer than this: not detected (m)
  range_max_m: 6.0                # farther than this: not detected (m)
  fov_rad: 1.5                    # horizontal field of view of the head camera (rad, ~86 deg)
  position_noise_m: 0.0           # std of Gaussian noise on the detected x and y (m)
  yaw_noise_rad: 0.0              # std of Gaussian noise on the detected heading (rad)
  dropout_prob: 0.0               # probability of missing a visible person in one cycle, in [0, 1)
  track_timeout_s: 0.5            # a track undetected for longer is lost; the next detection gets new body/face/voice ids (s)
  occlusion_margin_m: 0.4         # walls/furniture hide people (line of sight), except within this of the person, e.g. a chair (m)
  hearing_range_m: 4.0            # someone speaking within this of the camera is detected out of view too: the microphones (m; 0: never)
publisher:                        # REP-155 frames and speech
  body_height_standing_m: 0.95    # body_<id> frame (mid-hips) above the floor, standing (m)
  body_height_sitting_m: 0.55     # ... sitting (m)
  face_height_standing_m: 1.60    # face_<id> frame above the floor, standing (m)
  face_height_sitting_m: 1.20     # ... sitting (m)
  speech_language: en-GB          # LiveSpeech.language of scripted utterances
  speech_wait_s: 2.0              # an utterance on a voice just tracked waits this long for its listeners to connect (s)
labels:                           # social ground truth for training (ground_truth.social_labels; not published)
  facing_max_rad: 0.5             # faces the robot: the robot within this of the person's heading (rad)
  approach_min_mps: 0.2           # approaches: closing speed toward the robot above this (m/s) ...
  approach_range_m: 5.0           # ... from within this distance of the robot (m)
  addressee_max_rad: 0.6          # a speaker addresses the robot or the person they face within this (rad)
