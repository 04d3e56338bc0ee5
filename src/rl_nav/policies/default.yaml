algo: d3qn
action: discrete
env:
  control:
    period_s: 0.2
    substeps: 2
    allow_reverse: false
  observation:
    size_m: 6.4
    resolution_m: 0.2
    obstacles: static_map
    range_m: 3.2
    goal: waypoint
    people_source: 'true'
    velocity_channels: true
    max_person_speed_mps: 1.5
    max_goal_distance_m: 30.0
  termination:
    goal_tolerance_m: 0.3
    heading_tolerance_rad: null
    max_steps: 300
  reward:
    progress: 1.0
    success_bonus: 10.0
    collision_penalty: 10.0
    intimate_penalty: 0.25
    personal_penalty: 0.03
    time_penalty: 0.01
    smoothness_penalty: 0.01
    intimate_radius_m: 0.45
    personal_radius_m: 1.2
seed: 1
n_envs: 2
steps: 400000
hyperparameters:
  learning_rate: 0.0003
  buffer_size: 100000
  learning_starts: 5000
  batch_size: 64
  gamma: 0.99
  train_freq: 4
  gradient_steps: 1
  target_update_interval: 2000
  exploration_fraction: 0.1
  exploration_final_eps: 0.05
encoder: {}
scenario:
  n_people:
  - 0
  - 8
  role_weights:
    standing: 0.3
    seated: 0.1
    walking: 0.5
    group: 0.1
  goal_weights:
    pose: 0.6
    person: 0.2
    group: 0.2
timesteps: 150000
wall_time_s: 2400.0
checkpoint: 'checkpoints/d3qn_150000_steps.zip of the run `train.py --algo d3qn --steps
  400000 --seed 1 --envs 2 --set gamma=0.99 --set batch_size=64 --scenario ''goal_weights={pose:
  0.6, person: 0.2, group: 0.2}''` (stopped after 59 min at 215k steps; chosen on
  validation episodes)'
