# PPO on SnakeSlope-v7 with the serpenoid (issue 31 item 5): go uphill on the id's 5 deg slope
# from a seeded start heading, backward_friction 0.3 (the id's). The serpenoid steers with its
# own turn parameter, so the policy has one clear handle on its heading; shape_kwargs {} drops
# the id's sidewinding turn switch.
# - init_action: the best serpenoid of a grid steered uphill by the proportional law (gain 4,
#   start heading 0, reset seed 10000, 20 s; 2026-12-20): amplitude 1.0 rad (the family's bound),
#   1.2 waves, turn 0, 0.4 Hz: 0.066 m/s uphill; 0.9 rad 0.049, 0.3 / 0.5 Hz 0.055 / 0.044 --
#   big and slow; faster waves slip back (benchmarks/gaits/slope_climb.py's serpenoid rows).
# - uphill_weight 10 (per m/s): the scripted climb is ~0.04 m/s while the gait's power costs
#   0.01 x 5-7 W a step, so at the task's weight 1 standing still would pay best.
# path_ppo.yaml's PPO settings (its exploration, log_std_init -1.6, found the path's turn).
env_id: snake_env:SnakeSlope-v7
env_kwargs:
  shape: serpenoid
  shape_kwargs: {}
  n_segments: 8
  uphill_weight: 10.0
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
init_action: [1.0, -0.0666667, 0.0, 0.2666667]  # amplitude 1.0 rad, 1.2 waves, turn 0, 0.4 Hz
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
