# Issue 13 item 2 (v4; history): PPO on SnakePath (configs/path_ppo.yaml as shipped then, at
# a91e0e7: the make-train settings in the head frame, starting at the scripted forward gait,
# 49 152 steps), 3 seeds, 10 evaluation episodes each (success, lateral error, time to the end).
# Each collected trial's config.yaml (benchmarks/results/sweeps/path) holds what ran; path_ppo.yaml
# is now issue 30's, so run configs/sweeps/path_v6.yaml for today's path policies.
name: path
base: configs/path_ppo.yaml
grid:
  seed: [0, 1, 2]
episodes: 10
