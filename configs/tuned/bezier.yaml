# bezier: configs/forward_ppo.yaml with shape bezier, its PPO settings tuned by `snake tune`
# (agents/tune_families.py, issue 12): 6 Optuna trials of 32768 env steps on snake_env:SnakeForward-v4,
# TPE after 4 trials (the first two are the base and the quieter base, then random), median pruning after 4 trials at
# every 8192-step evaluation, training seed 0; 5 complete, 1 pruned. Score: mean return of
# 3 deterministic episodes. Best: trial 0, 104; the base config scored 104, the base with log_std_init -3 scored 81.53.
# The policy starts at the family's scripted gait (benchmarks/results/sweeps/scripted).
# Record of the study: benchmarks/results/tuned/bezier.json.
env_id: snake_env:SnakeForward-v7
env_kwargs:
  shape: bezier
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
    log_std_init: -2.0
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
