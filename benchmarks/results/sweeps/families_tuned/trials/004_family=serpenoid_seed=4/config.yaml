env_id: snake_env:SnakeForward-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
eval_env_kwargs: {}
algo: PPO
policy: MlpPolicy
algo_kwargs:
  n_steps: 512
  batch_size: 128
  n_epochs: 10
  learning_rate: 0.001
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 1.0e-08
  policy_kwargs:
    net_arch:
      pi:
      - 64
      - 64
      vf:
      - 64
      - 64
    activation_fn: tanh
    log_std_init: -3.0
n_envs: 2
vec_env: dummy
total_timesteps: 65536
seed: 4
critic_warmup: 0
eval_freq: 16384
eval_episodes: 3
checkpoint_freq: 16384
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
device: cpu
torch_threads: 1
baseline:
  budget: 128
  popsize: 8
  sigma0: 0.5
  episode_steps: 200
  episodes_per_candidate: 2
  eval_episodes: 10
  n_workers: 2
  x0: family
init_action:
- -0.04560617730021477
- -0.24421292543411255
- -0.013836325146257877
- 0.8336635231971741
init_std: null
mirror: false
init_model: null
