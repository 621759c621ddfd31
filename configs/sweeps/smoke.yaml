# A sweep that runs in about a minute: two families x two seeds, 2048 steps each.
name: smoke
base: configs/forward_ppo.yaml
grid:
  env_kwargs.shape: [serpenoid, sidewinding]
  seed: [0, 1]
overrides:
  total_timesteps: 2048
  init_action: null   # from SB3's initialisation: the base's warm start is serpenoid's gait
  algo_kwargs.n_steps: 256
  algo_kwargs.batch_size: 64
  eval_freq: 1024
  eval_episodes: 1
  checkpoint_freq: 1024
  env_kwargs.max_episode_steps: 50
episodes: 2
