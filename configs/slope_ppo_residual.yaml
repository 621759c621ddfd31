# Residual PPO on SnakeSlope-v7 (issue 31 item 5): the serpenoid's scripted climb -- its
# gait steered uphill by the proportional law at the tuned gain 1 (benchmarks/gaits/
# slope_climb.py: +0.069 m/s on seeds 10000-10019) -- is the env's action for a zero policy
# output (env_kwargs.residual, snake_env.steering); the policy learns a correction of up to
# 0.25 per entry on top of it. PPO's initial mean action is ~0, so training starts at the
# scripted climb; no init_action (that would shift the correction, not the gait).
# Otherwise configs/slope_ppo_serpenoid.yaml (uphill_weight 10, its PPO settings), 65 536 steps.
env_id: snake_env:SnakeSlope-v7
env_kwargs:
  shape: serpenoid
  shape_kwargs: {}
  n_segments: 8
  uphill_weight: 10.0
  residual:
    gait: [1.0, -0.0666667, 0.0, 0.2666667]  # amplitude 1.0 rad, 1.2 waves, turn 0, 0.4 Hz
    gain: 1.0
    scale: 0.25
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
init_action: null
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
