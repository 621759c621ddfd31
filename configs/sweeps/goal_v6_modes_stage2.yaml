# Issue 30 item 3, SnakeGoal, pure RL on the curvature modes, stage two: each seed's
# goal_v6_modes policy trained 65 536 steps more with the same reward
# (configs/goal_ppo_modes_stage2.yaml), 196 608 env steps in all; scored on the modes seeker's
# 20 goals from reset seed 10000, which no training run resets with.
name: goal_v6_modes_stage2
base: configs/goal_ppo_modes_stage2.yaml
grid:
  seed: [0, 1, 2]
episodes: 20
eval_seed: 10000
overrides:
  env_id: snake_env:SnakeGoal-v6  # made on v6: the base config has moved on to v7
