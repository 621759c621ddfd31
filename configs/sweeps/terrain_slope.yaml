# Issue 13 item 3, the fourth ground: terrain.yaml's protocol on a 5 deg slope (rising towards
# -x: uphill along the heading at reset). Not the env's default 10 deg: there every scripted gait
# slides back at 0.8-2.7 m/s (README, Terrain), since a body lying along the incline holds only
# up to atan(0.03) = 1.7 deg; on 5 deg rolling climbs and the planar gaits slide slowly, so there
# is something to learn. The planar serpenoid and the 3-D
# sidewinding, 3 seeds, PPO with the default config, the policy starting at the family's
# flat-tuned scripted gait (configs/sweeps/scripted.yaml), 65 536 steps. A sweep of its own so
# that terrain.yaml's finished trials keep their names; docs/RESULTS.md section 8 puts its column
# beside theirs, and benchmarks/gaits/terrain_scripted.py runs the same starting gaits on it.
name: terrain_slope
base: configs/forward_ppo.yaml
grid:
  seed: [0, 1, 2]
  ground:
    - {env_kwargs.terrain: slope, env_kwargs.terrain_kwargs: {angle: 5}}
  family:
    - env_kwargs.shape: serpenoid
      init_action: benchmarks/results/sweeps/scripted/trials/000_shape=serpenoid_sigma0=0.5/baseline.json
    - env_kwargs.shape: sidewinding
      init_action: benchmarks/results/sweeps/scripted/trials/002_shape=sidewinding_sigma0=0.5/baseline.json
overrides:
  total_timesteps: 65536
  eval_freq: 16384
  checkpoint_freq: 16384
episodes: 10
