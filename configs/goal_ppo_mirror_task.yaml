# Issue 30, SnakeGoal, pure RL (the headline row): configs/goal_ppo_mirror.yaml with an
# observation that does not swing with the gait: observe [previous_action, task] -- the goal
# from the COM in the body-axis frame (frame: body) and the policy's own last action, without
# the joint angles and speeds, the head-frame gravity and COM velocity and the gait phase.
# - Why: the mirrored policies of goal_v6_mirror_stage2 read the gait through those parts and
#   modulated the turn with it, step to step (seed 0, goal 10000: -1.0, -0.47, -0.18, -0.83,
#   -0.18, -1.0 ... over 175 steps, mean |turn| 0.70), where the seeker holds -1 and arrives in
#   31 steps; on the 14 goals the seeker reaches they took 7.5-10.7 s against its 3.64 s
#   (probe of 2026-12-23, docs/tasks.md). With only the goal and its own action the policy sees
#   what the seeker sees.
# - One stage of 196 608 steps (the issue's budget is 200k) with the learning rate falling
#   linearly from 1e-3 (goal_v6_mirror: 1e-3 for 131 072 steps, then 3e-4 for 65 536). The
#   runs were stopped at 100-120 k steps and resumed (snake train --resume: the same model,
#   optimizer, statistics and step counter).
# - Tried beside it and stopped (2026-12-23): this config with the goal task's turn_reach
#   (the progress path ends within the success radius of the goal) and 131 072 steps: seed 0
#   went straight at every goal (turn 0.0, 0 of 5 evaluation goals at 16-49 k steps), seeds 1
#   and 2 reached 1-3 of 5 at 16-65 k steps, behind this config's runs at the same steps.
# Everything else is goal_ppo_mirror's:
env_id: snake_env:SnakeGoal-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
  frame: body
  progress_weight: 1.0
  turn_radius: 0.6
  time_cost: 0.5
  max_episode_steps: 200
  observe: [previous_action, task]
eval_env_kwargs:
  max_episode_steps: 400  # SnakeGoal's own episodes, as the yardstick's
algo: PPO
policy: MlpPolicy
algo_kwargs:
  n_steps: 512            # per env; rollout = n_steps * n_envs
  batch_size: 128
  n_epochs: 10
  learning_rate: lin_1e-3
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
total_timesteps: 196608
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
init_action: [-0.38366565, -0.116166726, -0.022827359, 0.9993293]  # v6's make-train gait
init_std: [0.1, 0.1, 0.6, 0.1]  # per action dimension, in place of log_std_init
mirror: true              # the mirror-symmetric policy (agents/mirror.py)
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
