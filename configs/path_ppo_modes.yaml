# Issue 30, SnakePath stage one, pure RL on the curvature modes: configs/path_ppo.yaml's
# reward and PPO settings with the modes without their pitch modes (shape_kwargs n_pitch 0;
# the first modes run with them reached 0 of 20 paths, docs/tasks.md), from the scripted
# modes gait. Stage two is configs/path_ppo_tracking_modes.yaml.
env_id: snake_env:SnakePath-v7
env_kwargs:
  shape: modes
  shape_kwargs: {n_pitch: 0}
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
init_action: [0.0, 0.0, 0.81792003, 0.5]  # the scripted modes gait (yaw0, yaw1, yaw2, frequency)
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
