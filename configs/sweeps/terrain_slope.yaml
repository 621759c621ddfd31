# Issue 13 item 3, the fourth ground: terrain.yaml's protocol on the env's default slope (10 deg,
# rising towards -x, uphill along the heading at reset). The planar serpenoid and the 3-D
# sidewinding, 3 seeds, PPO with the default config, the policy starting at the family's
# flat-tuned scripted gait (configs/sweeps/scripted.yaml), 65 536 steps. A sweep of its own so
# that terrain.yaml's finished trials keep their names; docs/RESULTS.md section 8 puts its column
# beside theirs, and benchmarks/terrain_scripted.py runs the same starting gaits on it.
name: terrain_slope
base: configs/forward_ppo.yaml
grid:
  seed: [0, 1, 2]
  env_kwargs.terrain: [slope]
  family:
    - env_kwargs.shape: serpenoid
      init_action: benchmarks/results/sweeps/scripted/trials/000_shape=serpenoid/baseline.json
    - env_kwargs.shape: sidewinding
      init_action: benchmarks/results/sweeps/scripted/trials/001_shape=sidewinding/baseline.json
overrides:
  total_timesteps: 65536
  eval_freq: 16384
  checkpoint_freq: 16384
episodes: 10
