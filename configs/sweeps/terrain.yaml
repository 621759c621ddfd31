# Issue 13 item 3: which families learn to move on which ground. The planar serpenoid and the 3-D
# sidewinding, from SB3's start (no flat-ground warm start), 3 seeds, on the env's default rough
# ground (2 cm), stairs (2 cm rise) and pegs. docs/RESULTS.md section 8 sets them beside the
# flat-tuned scripted gaits of benchmarks/terrain_families.py.
name: terrain
base: configs/forward_ppo.yaml
grid:
  seed: [0, 1, 2]
  env_kwargs.terrain: [rough, stairs, pegs]
  env_kwargs.shape: [serpenoid, sidewinding]
overrides:
  total_timesteps: 200000
  init_action: null
  eval_freq: 16384
  checkpoint_freq: 16384
episodes: 10
