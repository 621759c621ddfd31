# PPO on SnakePath-v7 (follow a seeded path: lines, arcs, S-bends) with the serpenoid gait family
# (issue 30). Evaluation reports the corridor success rate, the lateral error (mean, max) and the
# time to the end of the path.
# - frame: body -- the path points are observed from the COM in the body-axis frame, which does
#   not swing with the gait (the head frame swings 40 deg with the make-train gait's phase).
# - end_off_corridor: true in training only (eval_env_kwargs turns it off): an episode whose COM
#   left the corridor cannot succeed any more, so it ends instead of wandering for 400 steps.
#   Without it the first v6 pilot (head-frame weights 1/1) learned to stand still by 65k steps:
#   a lost episode's lateral penalty grows with the distance, standing still costs nothing.
# - progress_weight 5, lateral_weight 5 (per m/s, per m): the progress over a whole path pays
#   about 5 x its length / dt, a lateral error of 5 cm costs 0.25 per step.
# Starts at the scripted forward gait (init_action) with make train's PPO settings.
env_id: snake_env:SnakePath-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
  frame: body
  lateral_weight: 5.0
  progress_weight: 5.0
  end_off_corridor: true
eval_env_kwargs:
  end_off_corridor: false   # scored on whole episodes, as the yardstick is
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
total_timesteps: 98304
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
init_action: [-0.045606177, -0.24421293, -0.013836325, 0.8336635]  # the scripted forward gait
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
