# ARI's mobile base controller limits (PAL's public ARI configuration), loaded as
# /mobile_base_controller/*. Read with spring_common.robot_model.BaseLimits.from_params().
# Geometry (wheel radius and separation, base radius) comes from the robot description.
linear:
  x:
    max_velocity: 1.0        # m/s, forward
    min_velocity: -0.2       # m/s, backward (negative)
    max_acceleration: 1.0    # m/s^2
angular:
  z:
    max_velocity: 2.0944     # rad/s (120 deg/s), either direction
    max_acceleration: 2.0944 # rad/s^2 (120 deg/s^2)
cmd_vel_timeout: 0.25        # s: the base stops when no command came for this long
