# PPO on SnakePole-v7 (climb a vertical pole, radius 0.05 m) with the helix family, 12 segments.
# Evaluation reports success_rate (COM 0.3 m above its start) and `climbed` (m). No scripted
# helix gait climbs (benchmarks/gaits/pole_climb.py: the coil slides down the pole; README, "SnakePole"),
# so there is no gait to start from: the policy starts at SB3's initialisation. Not trained yet.
env_id: snake_env:SnakePole-v7
env_kwargs:
  shape: helix
  terrain: pole
  n_segments: 12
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
    log_std_init: -1.0
n_envs: 2
vec_env: auto            # subproc when n_envs > 1; dummy: all envs in one process
total_timesteps: 200000
seed: 0
eval_freq: 16384
eval_episodes: 5
checkpoint_freq: 16384
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
device: cpu
torch_threads: 1
baseline:
  budget: 96
  popsize: 8
  sigma0: 0.5
  episode_steps: 300
  episodes_per_candidate: 1
  eval_episodes: 5
  n_workers: 2
init_action: null
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
