# Issue 31 item 5: PPO climbing SnakeSlope-v6 (5 deg, backward_friction 0.3, a seeded start
# heading) with the serpenoid from its scripted gait steered by nothing (configs/
# slope_ppo_serpenoid.yaml, 98 304 steps), 3 training seeds, scored on the scripted climb's 20
# reset seeds 10000-10019 (benchmarks/gaits/slope_climb.py --episodes 20), which no training run
# resets with.
name: slope_v6_serpenoid
base: configs/slope_ppo_serpenoid.yaml
grid:
  seed: [0, 1, 2]
episodes: 20
eval_seed: 10000
overrides:
  env_id: snake_env:SnakeSlope-v6  # made on v6: the base config has moved on to v7
