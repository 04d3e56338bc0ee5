# The social state node (nodes/social_state_node.py), loaded as ~ parameters.
rate_hz: 10.0                  # analysis and publishing rate (Hz, default 10)
map_frame: map                 # frame of positions and of the robot pose (default map)
base_frame: base_footprint     # the robot's base frame (default base_footprint)
stale_after_s: 1.0             # a person whose TF is older than this is not seen (s, default 1)
publish_engagement: true       # publish /humans/persons/<id>/engagement_status (default true)
intent_estimator: ""           # who wants to interact: "module:Class" built as Class(analyzer params); "" = geometric (default "")
engagement_estimator: ""       # engagement: "module:Class" likewise; "" = geometric (default "")
analyzer:
  departure_s: 3.0             # unseen for this long: the person left (s, default 3; the camera
                               # loses people while the robot turns: not a departure)
  facing_tolerance_rad: 0.5    # the robot within this angle of a person's heading: facing (rad, default 0.5)
  interact_distance_m: 2.5     # wants to interact: closer than this (m, default 2.5) ...
  interact_hold_s: 2.0         # ... standing and facing the robot for this long (s, default 2)
  max_speed_mps: 0.4           # ... moving slower than this (m/s, default 0.4)
  release_s: 2.0               # no longer wants to interact after this long not facing/close (s, default 2)
  field_of_attention_rad: 1.0  # engagement: gaze score falls to 0 at this angle (rad, default 1.0)
  engagement_distance_m: 4.0   # engagement: proximity score falls to 0 at this distance (m, default 4)
  window_s: 2.0                # engagement: averaging window (s, default 2)
  engaging_threshold: 0.2      # engagement: mean score above this: engaging (default 0.2)
  engaged_threshold: 0.45      # engagement: mean score above this: engaged (default 0.45; > engaging_threshold)
