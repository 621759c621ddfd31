# PPO on SnakeForward-v7 with the serpenoid gait family: the `make train` config.
# Sized so `make train` (train + evaluate + baseline) fits in 10 minutes on 2 CPU cores.
# This file is also embedded in agents/config.py (DEFAULT_CONFIG): `snake train` without a
# config uses it, and tests/test_configs.py checks the two are identical.
env_id: snake_env:SnakeForward-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
algo: PPO
policy: MlpPolicy
algo_kwargs:
  n_steps: 512            # per env; rollout = n_steps * n_envs
  batch_size: 128
  n_epochs: 10
  learning_rate: 0.001
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [64, 64], vf: [64, 64]}
    activation_fn: tanh
    log_std_init: -2.0    # exploration std 0.135 around the starting gait (init_action)
n_envs: 2
vec_env: auto            # subproc when n_envs > 1; dummy: all envs in one process
total_timesteps: 49152
seed: 0
eval_freq: 16384          # in total env steps (divided by n_envs for the callback)
eval_episodes: 3
checkpoint_freq: 8192     # in total env steps
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
device: cpu
torch_threads: 1
baseline:                 # `snake baseline`: CMA-ES over a constant action (scripted gait)
  budget: 128             # CMA-ES evaluations (one = episodes_per_candidate episodes), + the start
  popsize: 8
  sigma0: 0.5
  episode_steps: 200       # full-length episodes: a gait that slowly turns is not favoured
  episodes_per_candidate: 2
  eval_episodes: 10
  n_workers: 2
  x0: family              # CMA-ES start: the family's starting_gait (zeros but for bezier, modes)
# Warm start: the policy's mean action starts at the tuned scripted gait (tuned_action of
# benchmarks/results/scripted/forward_serpenoid.json, the gait make train compares with), so
# training learns what a constant gait cannot -- steering back to the target heading -- instead
# of searching the gait from a standing start. null: stable-baselines3's own initialisation.
init_action: [-0.045606177, -0.24421293, -0.013836325, 0.8336635]
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C; see README)
