# Training settings (rl_nav.training, nodes/train.py). `--set key=value` overrides a key of the
# chosen algorithm's section for one run; `--scenario key=value` one of `scenario`.
scenario:                  # rl_nav.scenarios.ScenarioConfig for the training episodes
  n_people: [0, 8]         # the evaluation set has 5; a wider range makes the policy general
  role_weights: {standing: 0.3, seated: 0.1, walking: 0.5, group: 0.1}
  goal_weights: {pose: 1.0}
checkpoint_every: 25000    # environment steps between checkpoints (all environments together)
# Per algorithm: keyword arguments of the SB3 class (policy_kwargs come from
# rl_nav.agents.encoder_policy_kwargs; `encoder` sets NavigationEncoder arguments).
algorithms:
  dqn: &dqn
    learning_rate: 3.0e-4
    buffer_size: 100000    # a transition holds two 4x32x32 float32 grids: ~3.3 GB at 100k
    learning_starts: 5000
    batch_size: 32
    gamma: 0.98
    train_freq: 4          # vectorised steps (x envs transitions) per gradient step
    gradient_steps: 1
    target_update_interval: 2000
    exploration_fraction: 0.1
    exploration_final_eps: 0.05
    mirror: true           # replay a random half of each batch left-right mirrored (grid rows
                           # reversed, people's vy, goal angle and w negated); --set mirror=false
  ddqn: *dqn
  d3qn: *dqn
  a2c:
    learning_rate: 7.0e-4
    n_steps: 16
    gamma: 0.98
    ent_coef: 0.01
  ppo:
    learning_rate: 3.0e-4
    n_steps: 256           # per environment: 1024 transitions per update with 4 environments
    batch_size: 256
    n_epochs: 4
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.01
  ddpg: &offpolicy_continuous
    learning_rate: 3.0e-4
    buffer_size: 100000
    learning_starts: 5000
    batch_size: 64
    gamma: 0.98
    train_freq: 4
    gradient_steps: 1
  td3: *offpolicy_continuous
  sac: *offpolicy_continuous
