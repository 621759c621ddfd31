# joint: configs/forward_joint_ppo.yaml with shape joint, its PPO settings tuned by `snake tune`
# (agents/tune_families.py, issue 12): 8 Optuna trials of 32768 env steps on snake_env:SnakeForward-v4,
# TPE after 4 trials (the first two are the base and the quieter base, then random), median pruning after 4 trials at
# every 8192-step evaluation, training seed 0; 5 complete, 2 fail, 1 pruned. Score: mean return of
# 3 deterministic episodes. Best: trial 1, -3.491; the base config scored -3.795, the base with log_std_init -2 scored -3.491.
# The policy starts at SB3's initialisation (joint space has no scripted gait).
# Record of the study: benchmarks/results/tuned/joint.json.
env_id: snake_env:SnakeForward-v7
env_kwargs:
  shape: joint
  n_segments: 8
algo: PPO
policy: MlpPolicy
algo_kwargs:
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 1.0e-08
  policy_kwargs:
    net_arch:
      pi:
      - 128
      - 128
      vf:
      - 128
      - 128
    activation_fn: tanh
    log_std_init: -2.0
n_envs: 2
vec_env: auto
total_timesteps: 300000
seed: 0
critic_warmup: 0
eval_freq: 20000
eval_episodes: 3
checkpoint_freq: 20000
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
  episodes_per_candidate: 1
  eval_episodes: 5
  n_workers: 1
  x0: family
init_action: null
