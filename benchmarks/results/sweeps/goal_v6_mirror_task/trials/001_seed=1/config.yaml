env_id: snake_env:SnakeGoal-v6
env_kwargs:
  shape: serpenoid
  n_segments: 8
  frame: body
  progress_weight: 1.0
  turn_radius: 0.6
  time_cost: 0.5
  max_episode_steps: 200
  observe:
  - previous_action
  - task
eval_env_kwargs:
  max_episode_steps: 400
algo: PPO
policy: MlpPolicy
algo_kwargs:
  n_steps: 512
  batch_size: 128
  n_epochs: 10
  learning_rate: lin_1e-3
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch:
      pi:
      - 64
      - 64
      vf:
      - 64
      - 64
    activation_fn: tanh
    log_std_init: -1.2
n_envs: 2
vec_env: auto
total_timesteps: 196608
seed: 1
critic_warmup: 0
eval_freq: 16384
eval_episodes: 5
checkpoint_freq: 16384
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
device: cpu
torch_threads: 1
baseline:
  budget: 96
  popsize: 8
  sigma0: 0.5
  episode_steps: 200
  episodes_per_candidate: 2
  eval_episodes: 5
  n_workers: 2
  x0: family
init_action:
- -0.38366565
- -0.116166726
- -0.022827359
- 0.9993293
init_std:
- 0.1
- 0.1
- 0.6
- 0.1
mirror: true
init_model: null
