# Issue 11, item 3: every action space with the same PPO settings, 5 seeds, 200k steps.
# One trial is one CPU; 30 trials take ~11 h on 2 cores -- run it on a cluster with --address.
# Seed-major (trials run in grid order): every family's seed 0 comes first, so a partial sweep
# already shows each family.
name: families
base: configs/forward_ppo.yaml
grid:
  seed: [0, 1, 2, 3, 4]
  env_kwargs.shape: [serpenoid, sidewinding, rolling, bezier, modes, joint]
overrides:
  total_timesteps: 200000
  init_action: null   # from SB3's initialisation: the base's warm start is serpenoid's gait
  eval_freq: 16384
  checkpoint_freq: 16384
episodes: 10
transfer:             # each policy also on other snake lengths (joint space cannot: its size changes)
  n_segments: [5, 12, 16]
