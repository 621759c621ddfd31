# Issue 30, SnakePath: residual PPO on the curvature modes' path follower
# (configs/path_ppo_residual_modes.yaml, 65 536 steps), 3 training seeds, scored on the
# follower's 20 paths from reset seed 10000 (benchmarks/gaits/path_steering.py --family modes),
# which no training run resets with.
name: path_v6_residual_modes
base: configs/path_ppo_residual_modes.yaml
grid:
  seed: [0, 1, 2]
episodes: 20
eval_seed: 10000
overrides:
  env_id: snake_env:SnakePath-v6  # made on v6: the base config has moved on to v7
