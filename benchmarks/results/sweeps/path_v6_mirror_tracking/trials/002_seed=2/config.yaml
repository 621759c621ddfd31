env_id: snake_env:SnakePath-v6
env_kwargs:
  shape: serpenoid
  n_segments: 8
  frame: body
  lateral_weight: 2.0
  tracking_scale: 0.05
  progress_weight: 5.0
  end_off_corridor: true
eval_env_kwargs:
  end_off_corridor: false
algo: PPO
policy: MlpPolicy
algo_kwargs:
  n_steps: 512
  batch_size: 128
  n_epochs: 10
  learning_rate: 0.0003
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
    log_std_init: -1.6
n_envs: 2
vec_env: auto
total_timesteps: 98304
seed: 2
critic_warmup: 0
eval_freq: 32768
eval_episodes: 5
checkpoint_freq: 32768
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
init_action: null
init_std: null
mirror: true
init_model: benchmarks/results/sweeps/path_v6/trials/00{seed}_seed={seed}
