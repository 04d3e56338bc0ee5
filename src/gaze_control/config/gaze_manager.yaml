# Gaze manager (gaze_manager.py): eyes first, then the head. Loaded as its private parameters.
# Angles in rad (degrees in the comments), times in s. Head limits come from /robot_description.
rate_hz: 20.0                 # control rate (Hz), default 20
eye_range_rad: 0.30           # (17 deg) beyond this eye offset the head turns at once; keep it below
                              # the eyes' own range (fake ARI: 20 deg yaw), default 0.30
follow_threshold_rad: 0.14    # (8 deg) eye offsets above this make the head follow after the delay, default 0.14
follow_delay_s: 1.0           # how long the eyes stay off-centre before the head follows (s), default 1.0
recenter_tolerance_rad: 0.035 # (2 deg) the head stops once it points at the gaze target this closely, default 0.035
joint_state_timeout_s: 0.5    # older /joint_states: the head is left alone, default 0.5
gaze_timeout_s: 1.0           # a current_gaze_target transform older than this is ignored (s), default 1.0
pid:                          # head motion when following (gentler than the LookAt server's)
  pan:
    kp: 3.0                   # 1/s, default 3.0
    ki: 0.0                   # 1/s^2, default 0 (the target is still: no lag to remove)
    kd: 0.05                  # default 0.05
    i_limit_radps: 0.3        # rad/s, default 0.3
    i_zone_rad: 0.05          # rad, default 0.05
  tilt:
    kp: 3.0
    ki: 0.0
    kd: 0.05
    i_limit_radps: 0.3
    i_zone_rad: 0.05
velocity_scale: 0.5           # fraction (0, 1] of the URDF velocity limit, default 0.5
horizon_s: 0.2                # trajectory point horizon (s), default 0.2
feedforward: 0.0              # weight [0, 1] of the target's rate, default 0 (eyes already track)
behind_margin_rad: 0.35       # (20 deg) see look_at.yaml, default 0.35
