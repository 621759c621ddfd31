# Issue 30, SnakePath, residual row for the curvature modes (an extra row beside the pure-RL
# one): the modes path follower -- the committed scripted modes gait with yaw0 set by the
# proportional law on the heading error to the path point 0.75 body lengths ahead, gain 2
# (benchmarks/gaits/path_steering.py --family modes: 20 of 20 unseen paths in the corridor,
# 0.023 m mean lateral error, 9.8 s) -- is the env's action for a zero policy output
# (env_kwargs.residual); the policy learns a correction on top of it.
# - gait: the committed scripted modes gait (yaw0 0: the follower's, which replaces it);
#   scale 0.5: the frequency and amplitudes may move by half their range (speed), the turn by
#   half of its on top of the law's.
# - the reward of the serpenoid's tracking stage (configs/path_ppo_tracking.yaml): progress
#   gated by exp(-(e / 0.05 BL)^2), lateral_weight 2, an episode ends off the corridor.
# - learning_rate 3e-4 (the tracking stage's: small steps from a policy that already
#   follows); PPO from its own start (mean action ~0: the follower); 65 536 steps.
# - shape_kwargs n_pitch 0: the yaw modes and the frequency only (a 4-D action; the gait's
#   pitch is 0, so a zero action is the same yardstick to the step: path seeds 10000 / 10001
#   end in 113 / 81 steps either way). With the pitch modes in the action, the exploration
#   noise alone breaks the gait: a 0.03 (normalized) Gaussian on pitch0 or pitch1 each step
#   makes the follower's episodes 1.5-3x longer and one of 3 leaves the corridor, while the
#   same noise on a yaw mode or the frequency changes nothing (probe, path seeds 20000-20002,
#   2026-12-22); a first run with them (scale 0.5, std 0.2) had 0.2 / 0.2 / 0 of its 5
#   evaluation paths at 32 768 steps and was stopped.
env_id: snake_env:SnakePath-v7
env_kwargs:
  shape: modes
  shape_kwargs: {n_pitch: 0}
  n_segments: 8
  frame: body
  lateral_weight: 2.0
  tracking_scale: 0.05
  progress_weight: 5.0
  end_off_corridor: true
  residual:
    gait: [0.0, 0.0, 0.81792003, 0.5]  # the scripted modes gait, yaw0 0
    gain: 2.0
    scale: 0.5
eval_env_kwargs:
  end_off_corridor: false   # scored on whole episodes, as the yardstick is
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
init_action: null        # PPO's own start: a ~0 mean, the follower
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
