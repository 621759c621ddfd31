# PPO on SnakePath-v6 (follow a seeded path: lines, arcs, S-bends) with the serpenoid gait family.
# Evaluation reports success_rate, lateral error (mean, max) and completion time.
# Started at the scripted forward gait (init_action) with make train's PPO settings and a lateral
# weight of 0.25 per m (the task's default 1.0 made every run slow down or stand still): seeds 0
# and 1 reached the end in 80 % and 100 % of episodes (README, "SnakePath").
env_id: snake_env:SnakePath-v6
env_kwargs:
  shape: serpenoid
  n_segments: 8
  lateral_weight: 0.25   # reward per m of lateral error (task default 1.0)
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
    log_std_init: -1.6
n_envs: 2
vec_env: auto            # subproc when n_envs > 1; dummy: all envs in one process
total_timesteps: 49152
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
  episode_steps: 200
  episodes_per_candidate: 2
  eval_episodes: 5
  n_workers: 2
init_action: [-0.38366565, -0.116166726, -0.022827359, 0.9993293]  # the scripted forward gait
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
