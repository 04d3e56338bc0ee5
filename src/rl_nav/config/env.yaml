# SocialNavEnv settings (rl_nav.env_config.load_env_config). Every key is optional (the value
# here is its default) and checked: an unknown key or a bad value fails at load.
control:
  period_s: 0.2            # simulated seconds per env step (5 Hz decisions)
  substeps: 2              # Simulation.step calls per env step; period_s/substeps: whole 1/rate_hz ticks
  allow_reverse: false     # continuous actions: v from the base's min_linear_mps (< 0) if true, else 0
observation:
  size_m: 6.4              # robot-centric grid side (m); with resolution 0.2 -> 32 x 32
  resolution_m: 0.2        # 0.1 (64 x 64) costs the CNN about 4x more per training step
  obstacles: static_map    # channel 0: a crop of the static map, or range_sensor (the simulated
                           # local grid, as /slam/grid_map; ray casting, about 1.1x slower)
  range_m: 3.2             # the range sensor's range (ray casting cost ~ range^2/res)
  goal: waypoint           # the goal input: the global path's waypoint (as the MPC's), or final
  people_source: "true"    # "true" (simulated people) or "perceived" (head camera tracks)
  velocity_channels: true  # channels 2-3: people's vx, vy in the robot frame (needs "true")
  max_person_speed_mps: 1.5
  max_goal_distance_m: 30.0
termination:
  goal_tolerance_m: 0.3
  heading_tolerance_rad: null   # null: reaching the position is enough
  max_steps: 300                # truncation
reward:                    # per step; penalties are magnitudes (subtracted). Scale: full speed
                           # gains at most 0.08 m of progress per step, so a penalty per step
                           # above that outweighs any progress (0.2 for the personal ring did:
                           # a first D3QN run learnt to stand and turn among people)
  progress: 1.0            # x metres gained toward the goal
  success_bonus: 10.0
  collision_penalty: 10.0
  intimate_penalty: 0.25   # x depth into the intimate zone, (r_i - d) / r_i
  personal_penalty: 0.03   # x depth into the personal ring, (r_p - max(d, r_i)) / (r_p - r_i)
  time_penalty: 0.01
  smoothness_penalty: 0.01 # x (|dv| / v_range + |dw| / w_range)
  intimate_radius_m: 0.45  # d: edge-to-edge distance, robot disc to the nearest person's disc
  personal_radius_m: 1.2
