# Issue 30, SnakeGoal, pure RL on the serpenoid with the mirror-symmetric policy, stage two:
# each seed's goal_v6_mirror policy (configs/goal_ppo_mirror.yaml, 131 072 steps) goes on for
# 65 536 more steps with the same reward, 196 608 in all (the issue's budget is 200k), as the
# modes' stage two did (configs/goal_ppo_modes_stage2.yaml). At 131 k seed 0 reached 20 of 20
# unseen goals by spiralling in (12.8 s), seeds 1 and 2 orbited most goals to the side
# (3 and 7 of 20); every seed goes on, so that the row is one protocol.
# - init_model: each seed's own stage-one run ({seed} is the seed): its weights, its
#   exploration std and its (mirror-symmetric) normalization statistics.
# - learning_rate 3e-4 (stage one: 1e-3): small steps from a policy that already turns to
#   the goal's side.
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
  learning_rate: 0.0003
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
init_action: null        # the start is init_model's
mirror: true              # the mirror-symmetric policy (agents/mirror.py)
init_model: benchmarks/results/sweeps/goal_v6_mirror/trials/00{seed}_seed={seed}
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
