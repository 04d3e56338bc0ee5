# Parameters of the fake ARI node (private namespace ~, read once into
# ari_fake_robot.config.FakeAriConfig; an unknown or bad value stops the node naming it).
# Robot geometry and limits are NOT here: they come from /robot_description (URDF) and
# /mobile_base_controller (spring_bringup/config/robot/base.yaml). The people have their own
# file, config/people.yaml, loaded under ~people.
# world_file: set by fake_ari.launch from its `world` argument (required, path to a world YAML).
rate_hz: 50.0                   # base integration, joint execution, /joint_states, /odom, TF (Hz), default 50
people_rate_hz: 10.0            # people simulation, perception and ROS4HRI publishing (Hz), default 10
local_grid_rate_hz: 5.0         # /slam/grid_map publishing (Hz), default 5
seed: 0                         # seed of the random generator (odometry noise, perception noise), default 0
odom_noise_linear: 0.0          # std of the relative error of each step's distance in odometry (1), default 0 (odom == map)
odom_noise_angular: 0.0         # std of the relative error of each step's rotation in odometry (1), default 0
collision_report_period_s: 1.0  # while a collision lasts, ~collision and the log repeat at most this often (s), default 1
look_at_timeout_s: 0.0          # eyes go back to rest this long after the last /robot_face/look_at (s); 0 = hold, default 0
hold_timeline: false            # people stand still at their initial poses (perceived, published) and the world's
                                # timeline waits until a message on ~start_timeline (std_msgs/Empty), default false
initial_joints:                 # start positions (rad), clamped to the URDF limits; others start at 0 (clamped), default {}
  arm_left_2_joint: 0.1
  arm_left_4_joint: 0.1
  arm_right_2_joint: 0.1
  arm_right_4_joint: 0.1
local_grid:                     # /slam/grid_map: robot-centric, frame base_footprint, robot at the centre
  size_m: 6.0                   # side of the square grid (m), default 6
  resolution_m: 0.05            # cell size (m), default 0.05
  range_m: 5.0                  # sensor range (m), default 5
  fov_rad: 6.283185307          # sensor field of view, centred on the robot's x axis (rad), default 2 pi
  sensor_offset_x_m: 0.0        # sensor position ahead of the base centre (m), default 0
  p_occupied: 0.95              # occupancy probability of a seen obstacle cell (0..1), default 0.95 (value 95)
  p_free: 0.05                  # occupancy probability of a seen free cell (0..1), default 0.05 (value 5)
  unknown: -1                   # value of unseen cells: -1 (nav_msgs unknown) or 50, default -1
eyes:                           # the eyes follow /robot_face/look_at; TF current_gaze_target shows where they look
  max_yaw_rad: 0.35             # eye range left/right of the head's direction (rad), default 0.35
  max_pitch_rad: 0.25           # eye range up/down (rad), default 0.25
  max_speed_radps: 6.0          # saturating eye speed per axis (rad/s), default 6
  gain_per_s: 20.0              # proportional gain of the eye motion (1/s), default 20
  rest_distance_m: 1.5          # without a target the eyes look straight ahead this far (m), default 1.5
camera:                         # ARI's head camera, rendered from the simulated people (ari_fake_robot.camera)
  enabled: false                # render and publish image, camera_info and the ROS4HRI 2-D topics, default false
  rate_hz: 5.0                  # frames per second (Hz), default 5
  width_px: 320                 # image width (px), default 320 (PAL's head camera: 1280 x 960, 4:3)
  height_px: 240                # image height (px), default 240
  hfov_rad: 1.3962634           # horizontal field of view (rad), default 1.396 (80 deg, PAL's ari_description)
  range_max_m: 10.0             # people farther than this are not drawn (m), default 10
  near_m: 0.1                   # body parts closer to the lens are not drawn (m), default 0.1
  noise_std: 3.0                # Gaussian pixel noise per frame, 0-255 scale, default 3
  light_jitter: 0.2             # brightness gain drawn per seed in [1 - j, 1 + j], default 0.2
  tint_jitter: 0.06             # per-channel colour gain drawn per seed in [1 - t, 1 + t], default 0.06
  light_gradient: 0.25          # side-to-side illumination difference drawn per seed in [-g, g], default 0.25
  face_max_rad: 1.4             # a face shows while the camera is within this of the person's facing (rad), default 1.4
  head_radius_m: 0.11           # drawn head radius (m), default 0.11
  shoulder_width_m: 0.38        # drawn shoulder width (m), default 0.38
  limb_width_m: 0.1             # drawn thickness of arms and legs (m), default 0.1
  step_hz: 1.8                  # walking cadence at 1 m/s: legs and arms swing (Hz), default 1.8
  wave_hz: 1.5                  # side-to-side frequency of a waving hand (Hz), default 1.5
  face_crop_px: 64              # side of the square /humans/faces/<id>/cropped image (px), default 64
  topic_ns: /head_front_camera/color  # image_raw and camera_info under it (PAL's ARI names), default /head_front_camera/color
