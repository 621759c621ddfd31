# Issue 30, SnakeGoal, pure RL (the headline row): configs/goal_ppo_turn.yaml with a
# mirror-symmetric policy (mirror: true, agents/mirror.py): the action for a goal on the right
# is, by construction, the mirror of the action for the same goal on the left, so the policy
# cannot settle on one turn for every goal (goal_ppo_turn's policies circled left on every
# goal: 11 / 15 / 11 of 20 unseen goals, docs/tasks.md). The serpenoid's mirror: the turn
# changes sign and the phase advances by pi; the env's obs mirror is exact to float32 over a
# rollout (tests/test_mirror.py). Everything else is goal_ppo_turn's:
# Issue 30, SnakeGoal, pure RL (the headline row): PPO on the serpenoid from the scripted
# forward gait, with the progress term measured along a turning path (turn_radius) instead of
# the straight line to the goal.
# - turn_radius 0.6 m: the make-train serpenoid's turning radius at full turn (its COM circles
#   on 0.59 m, 0.57 m/s; measured 2026-12-22). The progress term closes the length of the
#   shortest path from the COM along the body axis that turns no tighter than that
#   (snake_env.steering.turning_distance): for a goal behind the body the turn toward it pays
#   as progress, where the straight-line distance first grows (the earlier pure-RL runs,
#   configs/goal_ppo_bearing.yaml, slowed the gait to stand nearly still: docs/tasks.md). It is
#   a potential's difference, as the bearing term was, which it replaces (bearing_weight 0).
# - time_cost 0.5 per step and progress_weight 1 (per m/s; the task's default), success bonus
#   10: the time is the largest term, as it is the task's measure. A 200-step episode of the
#   make-train gait run straight away from a goal behind costs 114 in progress beside the 100
#   of time that standing still costs too; at progress_weight 5 (the earlier runs') it cost
#   570, six times what reaching a goal gains over standing, so slowing down paid. With 5 and
#   the init_std below, seed 0 reached 0 of 5 evaluation goals at 16 k steps at 0.02 m/s; with
#   1, 1 / 3 / 3 of 5 at 16 k / 32 k / 49 k (this config, seed 0).
# - frame: body -- the goal seen from the COM in the body-axis frame, which does not swing.
# - 200-step training episodes (20 s), the yardstick's 400-step episodes in evaluation.
# - init_std [0.1, 0.1, 0.6, 0.1] (amplitude, waves, turn, frequency): the turn explores wide,
#   the rest narrow. With log_std_init -1.2 (std 0.3 on every dimension; this config without
#   init_std, seed 0, 2026-12-22) the policy barely used the turn at 49 152 steps (mean turn
#   within +-0.08 on 8 unseen goals, its correlation with the bearing -0.1 to -0.3), lowered the
#   amplitude instead, and reached 0 of 5 evaluation goals at 16 k / 32 k steps while its
#   training episodes reached 16 % then 5 %; the same at turn_radius 0.3 (the gait slowed to
#   0.04 m/s). Noise on the amplitude or the frequency costs speed at once; noise on the turn
#   pays only after the body has turned, so with one std for all the gradient finds slowing
#   down first.
# - 131 072 steps (the issue's budget is 200k).
env_id: snake_env:SnakeGoal-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
  frame: body
  progress_weight: 1.0
  turn_radius: 0.6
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
init_action: [-0.38366565, -0.116166726, -0.022827359, 0.9993293]  # v6's make-train gait
init_std: [0.1, 0.1, 0.6, 0.1]  # per action dimension, in place of log_std_init
mirror: true              # the mirror-symmetric policy (agents/mirror.py)
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
