# Issue 11, items 1-2: the default config (make train's: PPO on serpenoid from the scripted
# gait, 49 152 steps) over 10 training seeds, each policy on 10 deterministic episodes (reset
# seeds 10000 + training seed onwards). The report compares them with the committed scripted
# gait (benchmarks/results/scripted/forward_serpenoid.json, make tune-gait). One trial is one
# process with both of its envs (make train runs them in two processes: the same policy).
name: default_seeds
base: configs/forward_ppo.yaml
grid:
  seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
episodes: 10
