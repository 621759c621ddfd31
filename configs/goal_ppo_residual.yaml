# Issue 30, SnakeGoal, residual row (an extra row beside the pure-RL one): the goal-seeking
# yardstick -- the make-train serpenoid with its turn set by the proportional law on the
# bearing from the body axis to the goal, gain 4 (benchmarks/gaits/goal_seeking.py: 14 of 20
# unseen goals, 3.6 s) -- is the env's action for a zero policy output (env_kwargs.residual,
# snake_env.steering); the policy learns a correction on top of it. The yardstick misses goals
# about 60-80 deg off the body axis within 0.8 m: the saturated turn circles them 0.2 m out
# (seeds 10007, 10008, 10016), so the correction may cancel a saturated turn: scale 1.
# - gait: forward_serpenoid.json's tuned_action with turn 0 (the yardstick's, which replaces it).
# - evaluation on SnakeGoal's own 400-step episodes, as the yardstick's; training 200 steps.
# - PPO from its own start (mean action ~0: the yardstick); 131 072 steps (budget 200k).
# The rest is the curriculum's: body frame, progress_weight 5.
env_id: snake_env:SnakeGoal-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
  frame: body
  progress_weight: 5.0
  max_episode_steps: 200
  residual:
    gait: [-0.38366565, -0.11616673, 0.0, 0.99932933]  # v6's make-train gait, turn 0
    gain: 4.0
    scale: 1.0
eval_env_kwargs:
  max_episode_steps: 400  # SnakeGoal's own episodes, as the yardstick's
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
total_timesteps: 131072
seed: 0
eval_freq: 32768
eval_episodes: 5
checkpoint_freq: 32768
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
init_action: null        # PPO's own start: a ~0 mean, the yardstick
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
