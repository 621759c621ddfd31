# Issue 30, SnakeGoal, pure RL (the headline): PPO on the serpenoid with the bearing term and
# a time cost (configs/goal_ppo_bearing.yaml, 131 072 steps), 3 training seeds, scored on
# the seeker's 20 goals from reset seed 10000 (benchmarks/gaits/goal_seeking.py), which no
# training run resets with. Not completed: the three runs of 2026-12-22 were stopped at
# 49-53k steps with 3 / 5 / 3 of these 20 goals reached (docs/tasks.md, SnakeGoal).
name: goal_v6_bearing
base: configs/goal_ppo_bearing.yaml
grid:
  seed: [0, 1, 2]
episodes: 20
eval_seed: 10000
overrides:
  env_id: snake_env:SnakeGoal-v6  # made on v6: the base config has moved on to v7
