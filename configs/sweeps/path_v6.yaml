# Issue 30 item 3: learned path following on SnakePath-v6 (configs/path_ppo.yaml: body-frame
# observations, training episodes end off the corridor, 98 304 steps), 3 training seeds, each
# policy on the 20 path seeds 10000-10019 that the yardstick (benchmarks/gaits/path_steering.py)
# is scored on and no training run resets with.
name: path_v6
base: configs/path_ppo.yaml
grid:
  seed: [0, 1, 2]
episodes: 20
eval_seed: 10000
overrides:
  env_id: snake_env:SnakePath-v6  # made on v6: the base config has moved on to v7
