# Issue 11, item 3: every action space learns SnakeForward the way make train does -- PPO with
# the default config's settings, the policy starting at the family's scripted gait (tuned by
# configs/sweeps/scripted.yaml, committed under benchmarks/results/sweeps/scripted/) -- 5 seeds,
# 65 536 steps as in families_tuned.yaml (item 3 allows 200k). Joint space has no scripted
# gait: it starts at SB3's initialisation with the same seeds and budget. Each policy is also
# evaluated on 5, 12 and 16 segments. families.yaml runs the shape families from SB3's start.
name: families_warm
base: configs/forward_ppo.yaml
grid:
  seed: [0, 1, 2, 3, 4]
  family:
    - env_kwargs.shape: serpenoid
      init_action: benchmarks/results/sweeps/scripted/trials/000_shape=serpenoid_sigma0=0.5/baseline.json
    - env_kwargs.shape: sidewinding
      init_action: benchmarks/results/sweeps/scripted/trials/002_shape=sidewinding_sigma0=0.5/baseline.json
    - env_kwargs.shape: rolling
      init_action: benchmarks/results/sweeps/scripted/trials/005_shape=rolling_sigma0=0.2/baseline.json
    - env_kwargs.shape: bezier
      init_action: benchmarks/results/sweeps/scripted/trials/007_shape=bezier_sigma0=0.2/baseline.json
    - env_kwargs.shape: modes
      init_action: benchmarks/results/sweeps/scripted/trials/008_shape=modes_sigma0=0.5/baseline.json
    - env_kwargs.shape: joint
      init_action: null
overrides:
  total_timesteps: 65536
  eval_freq: 16384
  checkpoint_freq: 16384
episodes: 10
transfer:
  n_segments: [5, 12, 16]
