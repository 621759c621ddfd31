# Issue 30 item 3, SnakeGoal, pure RL on the curvature modes (configs/goal_ppo_modes.yaml,
# 131 072 steps), 3 training seeds, scored on the modes seeker's 20 goals from reset seed
# 10000 (benchmarks/gaits/goal_seeking.py --family modes), which no training run resets with.
name: goal_v6_modes
base: configs/goal_ppo_modes.yaml
grid:
  seed: [0, 1, 2]
episodes: 20
eval_seed: 10000
overrides:
  env_id: snake_env:SnakeGoal-v6  # made on v6: the base config has moved on to v7
