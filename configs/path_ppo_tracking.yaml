# Issue 30, stage two of the path policy: the policies of configs/path_ppo.yaml (stage one,
# 98 304 steps on the plain progress reward, collected as sweep path_v6) go on for 98 304 more
# steps under the tracking gate, 196 608 in all (the issue's budget is 200k):
# - init_model: each seed's own stage-one run ({seed} is the seed).
# - tracking_scale 0.05: the progress term is weighted by exp(-(e / 0.05 body lengths)^2), so
#   progress pays in full on the path and half at 4.3 cm off it; lateral_weight 2 (stage one: 5)
#   keeps a pull back from farther off without a per-step loss that would make ending an
#   episode off the corridor pay (lateral_weight 15 on the plain reward: 9 of 20).
# - learning_rate 3e-4 (stage one: 1e-3): small steps from a policy that already follows.
# Trained from scratch on the gate (stage one's settings otherwise, seed 0, 98 304 steps) the
# policies reached only 10 / 9 of 20 paths (gate 0.05 / 0.1 body lengths).
env_id: snake_env:SnakePath-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
  frame: body
  lateral_weight: 2.0
  tracking_scale: 0.05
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
init_action: null        # the start is init_model's
init_model: benchmarks/results/sweeps/path_v6/trials/00{seed}_seed={seed}
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
