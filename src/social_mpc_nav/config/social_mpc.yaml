# Parameters of the social MPC navigation node (private namespace ~, read once into
# social_mpc_nav.config.NavConfig; an unknown or bad value stops the node, naming it).
# Robot limits and base radius are NOT here: they come from /robot_description (URDF) and
# /mobile_base_controller (spring_bringup/config/robot/base.yaml).
mpc:
  horizon_steps: 20         # N, steps of the receding horizon (1), default 20 (4 s at dt_s 0.2)
  dt_s: 0.2                 # step of the horizon (s), default 0.2
  w_goal: 1.0               # weight of the distance to the (way)point at every step (1/m), default 1
  w_terminal: 4.0           # extra weight of the distance at the horizon's end (1/m), default 4
  w_heading: 1.0            # weight of 1 - cos(heading error) near a goal with a heading (1), default 1
  lambda_obs: 40.0          # lambda_obs, weight of F_obs (1/m), default 40
  lambda_soc: 6.0           # lambda_soc, weight of F_soc (1), default 6
  lambda_u: 0.05            # lambda, weight of |u / u_max|^2 (1), default 0.05
  lambda_du: 0.2            # weight of |du / (a_max dt)|^2, smoothness (1), default 0.2
  inflation_m: 0.1          # obstacle margin r = base radius + inflation_m (m), default 0.1
  safety_margin_m: 0.05     # the safety check keeps the base's edge this far from obstacles on its stopping arc
                            # (m, at most inflation_m; the map's cells blur a wall by about this), default 0.05
  solver: fast              # fast (jitted projected gradient) | reference (SLSQP + jax), default fast
  fast_iterations: 25       # projected-gradient (Adam) iterations per start (1), default 25
  fast_learning_rate: 0.15  # step of the normalised controls (1), default 0.15
  fast_starts: 4            # parallel starts: warm, pursuit, stop, left, right (first k, 1..5), default 4
  reference_max_iter: 100   # SLSQP iteration limit (1), default 100
  reference_social: grid    # reference's social cost: grid (numpy grid, now) | predicted, default grid
  max_people: 16            # nearest people given to the MPC, padded (fixed jit shape) (1), default 16
  max_groups: 8             # nearest groups given to the MPC, padded (1), default 8
  window_m: 12.0            # side of the obstacle-cost window around the robot (m), default 12
  window_recentre_m: 1.5    # re-cut the window when the robot is this far from its centre (m), default 1.5
  social_grid_m: 10.0       # side of the reference's social grid and of the social map (m), default 10
social:
  amplitude: 1.0            # A, personal-space peak (1), default 1
  sigma_front_m: 0.7        # personal space in front of a standing person (m), default 0.7
  sigma_side_m: 0.45        # to the sides (m), default 0.45
  sigma_rear_m: 0.35        # behind (m), default 0.35
  speed_gain_s: 0.8         # sigma_front grows by speed_gain_s * walking speed (s), default 0.8
  sitting_scale: 0.7        # all sigmas of a seated person times this (1), default 0.7
  group_weight: 1.0         # w_g, group-space peak (1), default 1
  group_sigma_scale: 0.7    # sigma_m = this * group radius (mean member distance to the centre) (1), default 0.7
approach:
  person_distance_m: 1.1    # radius of the approach circle around a person (m), default 1.1
  group_margin_m: 0.8       # approach circle radius = group radius + this (m), default 0.8
  fov_rad: 3.49             # people's field of view, total angle (rad), default 3.49 (200 deg,
                            # the human horizontal visual field; pi leaves no point beside a small group)
  lambda_trg: 0.3           # lambda_trg: approach points need F_soc <= this (1), default 0.3
  samples: 72               # points on the approach circle (1), default 72
  on_no_pose: abort         # no valid segment: abort (UNREACHABLE) | wait (until one appears), default abort
planner:
  resolution_m: 0.1         # fast-marching grid cell (m), default 0.1
  cost_slowdown: 4.0        # speed field 1 / (1 + k proximity) near obstacles (1), default 4
  people_slowdown: 0.0      # > 0: the path's speed field also slows by 1 / (1 + k F_soc) in the spaces
                            # of people standing still and of groups (1 inside intimate space and
                            # o-spaces), so that it goes around them where it can; 0: the static map
                            # alone (1), default 0 (8 gave fewer o-space entries and less time in
                            # intimate space but 0.74 success against 0.78: social_mpc_nav README)
  keep_out: true            # the path goes around the disks the safety check keeps the robot out of
                            # (intimate space of people standing still, groups' o-spaces) where a way
                            # around exists, else through them (true|false), default true
  people_sight_level: 0.3   # a waypoint's line of sight crosses no cell of F_soc above this (1), default 0.3
  waypoint_max_m: 3.0       # waypoints at most this far apart (m), default 3
  waypoint_reached_m: 0.4   # a waypoint closer than this is passed (m), default 0.4
  replan_period_s: 1.0      # replan the path and the approach pose this often (s), default 1
modes:
  goal_tolerance_m: 0.15    # position tolerance of a pose goal (m), default 0.15
  yaw_tolerance_rad: 0.15   # heading tolerance at the end (rad), default 0.15
  rotate_gain: 1.5          # in-place turn: omega = gain * heading error (1/s), default 1.5
  join_tolerance_m: 0.3     # position tolerance of an approach pose (m), default 0.3
  follow_distance_m: 1.3    # FOLLOW keeps this distance to the person (m), default 1.3
  guide_slow_distance_m: 1.8  # GUIDE slows down when the person is farther (m), default 1.8
  guide_wait_distance_m: 3.0  # GUIDE waits when the person is farther (m), default 3
  guide_slow_factor: 0.4    # GUIDE's slow speed, fraction of the maximum (1), default 0.4
  intimate_radius_m: 0.45   # intimate space: the robot's edge never moves closer (m), default 0.45
  join_release_m: 1.0       # within this of the approach pose, the target's spaces weaken (m), default 1
  join_target_weight: 0.2   # ... to this fraction, so the robot can arrive (0..1], default 0.2
  release_level: 0.05       # ... as do (any mode) those whose personal space at the final pose
                            # exceeds this (1), default 0.05
  stuck_timeout_s: 30.0     # no 0.1 m of progress for this long: UNREACHABLE (s), default 30 (15 gave up in
                            # crowds that clear: 13 of the campaign's 58 failures reached the goal with 30)
  patience_s: 5.0           # no progress for this long: everyone's space weakens to join_target_weight,
                            # so the robot passes by (outside intimate space) rather than wait for the
                            # watchdog; shorter than stuck_timeout_s (s), default 5
  patience_progress_m: 0.5  # progress for patience: this much closer to the goal; a robot creeping
                            # back and forth in front of someone (0.1 m gains, enough for the
                            # watchdog) is not patient for ever (m), default 0.5
  memory_s: 5.0             # people out of view stay at their last pose this long; a target
                            # unseen this long is TARGET_LOST in FOLLOW; JOIN and GUIDE turn to
                            # look for it and lose it after 3x this (s), default 5
  still_memory_s: 30.0      # people standing still when last seen stay in the scene this long
                            # (s), default 30
  still_speed_mps: 0.15     # ... standing still: slower than this (m/s), default 0.15
node:
  rate_hz: 10.0             # control loop, nav_vel and feedback rate (Hz), default 10
  map_rate_hz: 2.0          # obstacle-cost update and /slam/* map publishing (Hz), default 2
  tf_timeout_s: 0.5         # robot pose older than this is stale: stop (s), default 0.5
  local_map_timeout_s: 2.0  # /slam/grid_map older than this is ignored (s), default 2
  person_timeout_s: 1.5     # a person whose TF is older than this is not seen (s), default 1.5
  stale_abort_s: 3.0        # stale pose or map for this long during a goal (or none this long after it came): FAILED (s), default 3
  local_map_size_m: 8.0     # side of the published local maps around the robot (m), default 8
