# Issue 30 item 3, stage two: each seed's path_v6 policy (configs/sweeps/path_v6.yaml) trained
# 98 304 steps more under the tracking gate (configs/path_ppo_tracking.yaml; init_model picks
# the seed's own stage-one run), 196 608 env steps in all; scored on the yardstick's 20 path
# seeds 10000-10019, which no training run resets with.
name: path_v6_tracking
base: configs/path_ppo_tracking.yaml
grid:
  seed: [0, 1, 2]
episodes: 20
eval_seed: 10000
overrides:
  env_id: snake_env:SnakePath-v6  # made on v6: the base config has moved on to v7
