env_id: snake_env:SnakeForward-v7
env_kwargs:
  shape: bezier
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
    log_std_init: -2.0
n_envs: 2
vec_env: dummy
total_timesteps: 65536
seed: 0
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
- 0.7788730263710022
- 0.9109533429145813
- -0.24070371687412262
- 0.3695323169231415
- 0.10851692408323288
- 0.32601284980773926
- -0.16383138298988342
- -0.461716890335083
- 0.371684193611145
- 0.0333070382475853
- 0.16727155447006226
- 0.6683767437934875
- 0.8048223853111267
init_std: null
mirror: false
init_model: null
