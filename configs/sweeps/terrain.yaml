# Issue 13 item 3: which families learn to move on which ground. The planar serpenoid and the 3-D
# sidewinding on the env's default rough ground (2 cm), stairs (2 cm rise) and pegs, 3 seeds,
# the way make train learns on flat ground: PPO with the default config, the policy starting at
# the family's flat-tuned scripted gait (configs/sweeps/scripted.yaml), 65 536 steps as in
# families_warm.yaml. (From SB3's start at 200k steps the sweep would cost three times the CPU.)
# docs/RESULTS.md section 8 sets them beside the same scripted gaits run on each ground by
# benchmarks/gaits/terrain_families.py.
name: terrain
base: configs/forward_ppo.yaml
grid:
  seed: [0, 1, 2]
  env_kwargs.terrain: [rough, stairs, pegs]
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
