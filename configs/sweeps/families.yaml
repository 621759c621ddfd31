# Issue 11, item 3: every action space with the same PPO settings, 5 seeds, 200k steps.
# One trial is one CPU; 30 trials take days on 2 cores -- run it on a cluster with --address.
name: families
base: configs/forward_ppo.yaml
grid:
  env_kwargs.shape: [serpenoid, sidewinding, rolling, bezier, modes, joint]
  seed: [0, 1, 2, 3, 4]
overrides:
  total_timesteps: 200000
  init_action: null   # from SB3's initialisation: the base's warm start is serpenoid's gait
  eval_freq: 16384
  checkpoint_freq: 16384
episodes: 10
