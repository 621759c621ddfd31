# Issue 30, SnakeGoal, pure RL on the curvature modes (the second family's headline row):
# configs/goal_ppo_bearing.yaml's reward and PPO settings with the modes in place of the
# serpenoid, without the pitch modes (shape_kwargs n_pitch 0: noise on them breaks a flat
# gait, docs/tasks.md), from the scripted modes gait. The modes turn on a tighter circle than
# the serpenoid (their seeker reaches 20 of 20 goals, the serpenoid's 14), so no goal sits
# inside the turning circle.
env_id: snake_env:SnakeGoal-v7
env_kwargs:
  shape: modes
  shape_kwargs: {n_pitch: 0}
  n_segments: 8
  frame: body
  progress_weight: 5.0
  bearing_weight: 2.0
  time_cost: 0.5
  max_episode_steps: 200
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
    log_std_init: -1.2
n_envs: 2
vec_env: auto            # subproc when n_envs > 1; dummy: all envs in one process
total_timesteps: 131072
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
init_action: [0.0, 0.0, 0.81792003, 0.5]  # the scripted modes gait (yaw0, yaw1, yaw2, frequency)
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
