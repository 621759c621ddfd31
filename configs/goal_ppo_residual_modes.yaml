# Issue 30, SnakeGoal, residual row for the curvature modes (an extra row beside the pure-RL
# one): the modes goal seeker -- the committed scripted modes gait with yaw0 set by the
# proportional law on the bearing from the body axis to the goal, gain 2
# (benchmarks/gaits/goal_seeking.py --family modes: 20 of 20 unseen goals, 2.73 s) -- is the
# env's action for a zero policy output (env_kwargs.residual); the policy learns a correction.
# The seeker already reaches every goal, so what is left to learn is speed (the learned modes
# forward policy runs 1.10 m/s against the scripted gait's 0.70): scale 0.5 lets the frequency
# and the amplitudes move by half their range without the exploration noise of a full-range
# correction on the turn.
# - gait: the committed scripted modes gait (yaw0 0: the seeker's, which replaces it).
# - evaluation on SnakeGoal's own 400-step episodes, as the seeker's; training 200 steps.
# - PPO from its own start (mean action ~0: the seeker); 65 536 steps (budget 200k).
# The rest is the serpenoid's residual row's (configs/goal_ppo_residual.yaml).
# - shape_kwargs n_pitch 0: the yaw modes and the frequency only (a 4-D action; the gait's
#   pitch is 0, so a zero action is the same yardstick to the step: path seeds 10000 / 10001
#   end in 113 / 81 steps either way). With the pitch modes in the action, the exploration
#   noise alone breaks the gait: a 0.03 (normalized) Gaussian on pitch0 or pitch1 each step
#   makes the follower's episodes 1.5-3x longer and one of 3 leaves the corridor, while the
#   same noise on a yaw mode or the frequency changes nothing (probe, path seeds 20000-20002,
#   2026-12-22). A first run with them (98 304 steps planned) reached its 5 evaluation goals
#   at 32 768 steps in 27 / 41 / 46 steps on average (seeds 0-2) and was stopped at ~52k for
#   this one (the path's first run had left the corridor: 0.2 / 0.2 / 0 of 5).
env_id: snake_env:SnakeGoal-v7
env_kwargs:
  shape: modes
  shape_kwargs: {n_pitch: 0}
  n_segments: 8
  frame: body
  progress_weight: 5.0
  max_episode_steps: 200
  residual:
    gait: [0.0, 0.0, 0.81792003, 0.5]  # the scripted modes gait, yaw0 0
    gain: 2.0
    scale: 0.5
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
total_timesteps: 65536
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
init_action: null        # PPO's own start: a ~0 mean, the seeker
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
