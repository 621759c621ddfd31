# Issue 30 item 3, SnakePath, pure RL on the curvature modes, stage one
# (configs/path_ppo_modes.yaml, 98 304 steps), 3 training seeds, scored on the modes follower's
# 20 path seeds from 10000 (benchmarks/gaits/path_steering.py --family modes), which no
# training run resets with. Stage two: configs/sweeps/path_v6_modes_tracking.yaml.
name: path_v6_modes
base: configs/path_ppo_modes.yaml
grid:
  seed: [0, 1, 2]
episodes: 20
eval_seed: 10000
overrides:
  env_id: snake_env:SnakePath-v6  # made on v6: the base config has moved on to v7
