# Issue 30, SnakeGoal stage two of the curriculum: the goals-ahead policy of
# configs/goal_ppo_ahead.yaml (65 536 steps, goal_bearing pi/2) goes on with goals at every
# bearing (the task's own draw, goal_bearing None) for 131 072 more steps, 196 608 in all (the
# issue's budget is 200k).
# - init_model: the stage-one run (snake train configs/goal_ppo_ahead.yaml writes runs/goal_ppo_ahead).
# Pilot (seed 0, stopped at 106 832 steps): 12 of 20 unseen goals in 6.9 s (docs/tasks.md).
# - learning_rate 3e-4 (stage one: 1e-3): small steps from a policy that already seeks goals.
# The rest is stage one's: body frame, progress_weight 5, 200-step episodes.
env_id: snake_env:SnakeGoal-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
  frame: body
  progress_weight: 5.0
  max_episode_steps: 200
algo: PPO
policy: MlpPolicy
algo_kwargs:
  n_steps: 512            # per env; rollout = n_steps * n_envs
  batch_size: 128
  n_epochs: 10
  learning_rate: 0.0003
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
init_action: null        # the start is init_model's
init_model: runs/goal_ppo_ahead   # snake train configs/goal_ppo_ahead.yaml's run folder
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
