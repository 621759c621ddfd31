# Issue 30, SnakeGoal, pure RL (the headline row): PPO on the serpenoid from the scripted
# forward gait, with two terms in the reward beside the task's progress and success:
# - bearing_weight 2 (per rad/s): the closing rate of the bearing from the body axis to the
#   goal, a potential's difference, so it pays for turning round first (the seeker's move)
#   without changing the best policy; a full-turn seeker closes the bearing at ~0.5 rad/s.
# - time_cost 0.5 per step: standing still loses. The v6 pilots without either learned to
#   stand still (half the goals lie behind the body, where the first steps of any forward gait
#   lose progress; docs/tasks.md). With the bearing term alone (this config without time_cost,
#   196 608 steps planned, seeds 0-2, 2026-12-22) the evaluation goals went from 0 / 4 / 1 of 5
#   at 16 384 steps to 0 / 1 / 0 at 32 768, the gait slowed to 0.02-0.03 m/s; stopped there.
#   A goal is worth 10 + 5 x its distance; 200 steps of standing cost 100. With both (this
#   config, seeds 0-2, 2026-12-22): 0 / 0 / 3 of 5 evaluation goals at 16 384 steps, 0 / 1 / 0
#   at 32 768, 0 / 0 / 1 at 49 152, where the 20 unseen goals (10000-10019) were 3 / 5 / 3 of
#   20 in 12.7-14.7 s; stopped at 49-53k steps. Does not learn the task yet.
# - frame: body -- the goal seen from the COM in the body-axis frame, which does not swing.
# - progress_weight 5 (per m/s), success bonus 10; 200-step training episodes (20 s), the
#   yardstick's 400-step episodes in evaluation.
# - log_std_init -1.2 (std 0.3; make train's -1.6 is 0.2): the turn must swing far.
# - 131 072 steps (the issue's budget is 200k; the residual row's budget).
env_id: snake_env:SnakeGoal-v7
env_kwargs:
  shape: serpenoid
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
init_action: [-0.38366565, -0.116166726, -0.022827359, 0.9993293]  # v6's make-train gait
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
