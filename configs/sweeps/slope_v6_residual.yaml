# Issue 31 item 5: residual PPO on SnakeSlope-v6 -- a correction learned on top of the
# serpenoid's scripted climb (its gait steered uphill at gain 1, configs/slope_ppo_residual.yaml,
# 65 536 steps), 3 training seeds, scored on the scripted climb's 20 reset seeds 10000-10019
# (benchmarks/gaits/slope_climb.py --episodes 20), which no training run resets with.
name: slope_v6_residual
base: configs/slope_ppo_residual.yaml
grid:
  seed: [0, 1, 2]
episodes: 20
eval_seed: 10000
overrides:
  env_id: snake_env:SnakeSlope-v6  # made on v6: the base config has moved on to v7
