# Issue 30, SnakeGoal stage one (a curriculum): goals ahead only. goal_bearing pi/2 draws every
# goal within 90 deg of the body axis at reset, where the gait's first steps already bring the
# head closer; the v6 pilots on goals at every bearing learned to stand still (docs/tasks.md:
# half the goals lie behind the body, where any forward motion first loses progress). Stage two
# (configs/goal_ppo.yaml) goes on from these weights with goals at every bearing.
# - frame: body -- the goal is observed from the COM in the body-axis frame, which does not
#   swing with the gait.
# - progress_weight 5 (per m/s; path_ppo.yaml's), success bonus 10; 200-step episodes (20 s:
#   the yardstick reaches a goal in 2.5-3.6 s, a lost episode need not run 40 s).
# Starts at the scripted forward gait (init_action) with path_ppo.yaml's PPO settings.
env_id: snake_env:SnakeGoal-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
  frame: body
  goal_bearing: 1.5707963267948966
  progress_weight: 5.0
  max_episode_steps: 200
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
