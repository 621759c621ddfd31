# serpenoid: configs/forward_ppo.yaml with shape serpenoid, its PPO settings tuned by `snake tune`
# (agents/tune_families.py, issue 12): 6 Optuna trials of 32768 env steps on snake_env:SnakeForward-v4,
# TPE after 4 trials (the first two are the base and the quieter base, then random), median pruning after 4 trials at
# every 8192-step evaluation, training seed 0; 5 complete, 1 pruned. Score: mean return of
# 3 deterministic episodes. Best: trial 1, 125; the base config scored 123.3, the base with log_std_init -3 scored 125.
# The policy starts at the family's scripted gait (benchmarks/results/sweeps/scripted).
# Record of the study: benchmarks/results/tuned/serpenoid.json.
env_id: snake_env:SnakeForward-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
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
vec_env: auto
total_timesteps: 49152
seed: 0
critic_warmup: 0
eval_freq: 16384
eval_episodes: 3
checkpoint_freq: 8192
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
