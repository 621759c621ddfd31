# Issue 13 item 3: sidewinding with its own tuned PPO settings on every ground. With the default
# config (terrain.yaml, terrain_slope.yaml) the policy loses the sidewinding gait it starts from
# on every ground; configs/tuned/sidewinding.yaml (snake tune, issue 12: the default config with
# log_std_init -3, i.e. less exploration noise) is the one families_tuned learns flat ground
# with. The same starting gait, budget, seeds and evaluation episodes as terrain.yaml.
name: terrain_tuned
grid:
  seed: [0, 1, 2]
  ground:  # the grounds of terrain.yaml and terrain_slope.yaml
    - env_kwargs.terrain: rough
    - {env_kwargs.terrain: slope, env_kwargs.terrain_kwargs: {angle: 5}}
    - env_kwargs.terrain: stairs
    - env_kwargs.terrain: pegs
  family:
    - env_kwargs.shape: sidewinding
      base: configs/tuned/sidewinding.yaml
      init_action: benchmarks/results/sweeps/scripted/trials/002_shape=sidewinding_sigma0=0.5/baseline.json
overrides:
  total_timesteps: 65536
  eval_freq: 16384
  checkpoint_freq: 16384
episodes: 10
