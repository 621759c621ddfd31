# Issue 11, item 3, for comparison with families_warm.yaml: the shape families learning from
# SB3's initialisation (mean action 0: the centre of each family's box, a standing or straight
# snake) instead of from their scripted gait, seed 0, 200k steps (item 3's most). Joint space
# starts there in families_warm too. Each policy is also evaluated on 5, 12 and 16 segments.
name: families
base: configs/forward_ppo.yaml
grid:
  seed: [0]
  env_kwargs.shape: [serpenoid, sidewinding, rolling, bezier, modes]
overrides:
  total_timesteps: 200000
  init_action: null   # from SB3's initialisation: the base's warm start is serpenoid's gait
  eval_freq: 16384
  checkpoint_freq: 16384
episodes: 10
transfer:             # each policy also on other snake lengths
  n_segments: [5, 12, 16]
