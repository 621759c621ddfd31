# Hyperparameters for RL Baselines3 Zoo, keyed by env id:
#   python -m rl_zoo3.train --algo ppo --env SnakeForward-v7 --gym-packages snake_env \
#       --conf-file configs/rl_zoo3/ppo.yml
# Same settings as configs/forward_ppo.yaml, goal_ppo.yaml and path_ppo.yaml, in the zoo's format
# (read with yaml.safe_load; policy_kwargs is a plain mapping; the zoo cannot name an
# activation function in YAML, and PPO's default, tanh, is the one the snake configs use).
SnakeForward-v7:
  env_kwargs:
    shape: serpenoid
    n_segments: 8
  normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
  n_envs: 2
  n_timesteps: 49152
  policy: MlpPolicy
  n_steps: 512
  batch_size: 128
  n_epochs: 10
  learning_rate: !!float 1e-3
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [64, 64], vf: [64, 64]}
    log_std_init: -2.0
  # forward_ppo.yaml's init_action (warm start at the scripted gait) has no zoo equivalent:
  # the zoo's policy starts at SB3's initialisation (mean action ~0, a standing snake)

SnakeGoal-v7:
  env_kwargs:
    shape: serpenoid
    n_segments: 8
  normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
  n_envs: 2
  n_timesteps: !!float 2e5
  policy: MlpPolicy
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: !!float 3e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [64, 64], vf: [64, 64]}
    log_std_init: -1.0

SnakePath-v7:
  env_kwargs:
    shape: serpenoid
    n_segments: 8
    frame: body
    lateral_weight: 5.0
    progress_weight: 5.0
    end_off_corridor: true   # path_ppo.yaml turns it off for evaluation; the zoo cannot
  normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
  n_envs: 2
  n_timesteps: 98304
  policy: MlpPolicy
  n_steps: 512
  batch_size: 128
  n_epochs: 10
  learning_rate: !!float 1e-3
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [64, 64], vf: [64, 64]}
    log_std_init: -1.6
  # path_ppo.yaml's init_action (warm start at the scripted gait) has no zoo equivalent

SnakePole-v7:
  env_kwargs:
    shape: helix
    terrain: pole
    n_segments: 12
  normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
  n_envs: 2
  n_timesteps: 200000
  policy: MlpPolicy
  n_steps: 512
  batch_size: 128
  n_epochs: 10
  learning_rate: !!float 1e-3
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [64, 64], vf: [64, 64]}
    log_std_init: -1.0

SnakeSlope-v7:
  env_kwargs:
    shape: sidewinding
    shape_kwargs: {turn: true}
    n_segments: 8
  normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
  n_envs: 2
  n_timesteps: 98304
  policy: MlpPolicy
  n_steps: 512
  batch_size: 128
  n_epochs: 10
  learning_rate: !!float 1e-3
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [64, 64], vf: [64, 64]}
    log_std_init: -1.6
  # slope_ppo.yaml's init_action (the scripted sidewinding gait) has no zoo equivalent
