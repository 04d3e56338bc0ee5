# /behaviour/look_at server (look_at_server.py), loaded as its private parameters.
# Angles in rad (degrees in the comments), times in s. Joint and velocity limits are not here:
# they come from the robot description (/robot_description), head_1_joint (pan) and head_2_joint (tilt).
rate_hz: 20.0                 # control rate (Hz), default 20
pid:                          # per joint: u = ff*rate + kp*e + ki*int(e) + kd*de/dt, u in rad/s
  pan:
    kp: 4.0                   # 1/s, default 4.0 (time constant 0.25 s)
    ki: 0.3                   # 1/s^2, default 0.3 (removes what lag the feed-forward leaves)
    kd: 0.05                  # s, default 0.05 (filtered derivative of the error)
    i_limit_radps: 0.3        # rad/s, default 0.3: cap on the integral term
    i_zone_rad: 0.05          # (3 deg) integrate only errors this small (no wind-up), default 0.05
  tilt:
    kp: 4.0                   # as pan
    ki: 0.3
    kd: 0.05
    i_limit_radps: 0.3
    i_zone_rad: 0.05
velocity_scale: 0.6           # fraction (0, 1] of the URDF velocity limit (3.0 rad/s -> 1.8), default 0.6
horizon_s: 0.2                # each trajectory point lies this far ahead (s), >= 1/rate_hz, default 0.2
feedforward: 1.0              # weight [0, 1] of the target's angular rate (tracking), default 1.0
behind_margin_rad: 0.35       # (20 deg) a target this close to straight behind keeps the head's side, default 0.35
tolerance_rad: 0.0175         # (1.0 deg) alignment tolerance for SUCCEEDED / OUT_OF_RANGE, default 0.0175
settle_ticks: 3               # ticks within tolerance before a goal succeeds, default 3
lost_timeout_s: 1.0           # a target unavailable this long ends the goal TARGET_LOST, default 1.0
frame_wait_s: 0.5             # how long a new goal waits for its TF frame before INVALID_GOAL, default 0.5
joint_state_timeout_s: 0.5    # /joint_states older than this: the goal FAILS (head held), default 0.5
joint_state_wait_s: 2.0       # how long a new goal waits for a first (or fresh) /joint_states before it FAILS, default 2.0
group_policy: center          # group goals look at: center | nearest (member) | speaking (member), default center
face_height:                  # person goals look at the person_<id> ground position at face height (m)
  standing_m: 1.6             # default 1.6
  sitting_m: 1.2              # default 1.2
  other_m: 1.4                # crouching, unknown posture; default 1.4
drive_eyes: true              # also send the target to /robot_face/look_at (eyes and head agree), default true
person_memory_s: 3.0          # a person seen this recently (s), not tracked now: a goal looks where they
                              # were last seen (TARGET_LOST after lost_timeout_s unless seen again);
                              # 0 = INVALID_GOAL at once, default 3.0
group_memory_s: 10.0          # a group published this recently (s), not now (fewer than two members in view): a
                              # goal looks where it was looked at then, as for a person; 0 = INVALID_GOAL at once, default 10.0
