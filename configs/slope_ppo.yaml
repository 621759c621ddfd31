# PPO on SnakeSlope-v7 (go uphill on a 5 deg slope from a random start heading; sidewinding with
# its turn, backward_friction 0.3 -- the id's kwargs) for issue 31 item 5. Not trained yet.
# Starts at the scripted sidewinding gait of the scripted sweep (configs/tuned/sidewinding.yaml's
# init_action) with turn 0 inserted before the frequency; make train's PPO settings with
# path_ppo.yaml's exploration (log_std_init -1.6: the turn has to be found from any heading).
env_id: snake_env:SnakeSlope-v7
env_kwargs:
  shape: sidewinding
  shape_kwargs: {turn: true}
  n_segments: 8
algo: PPO
policy: MlpPolicy
algo_kwargs:
  n_steps: 512            # per env; rollout = n_steps * n_envs
  batch_size: 128
  n_epochs: 10
  learning_rate: 0.001
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [64, 64], vf: [64, 64]}
    activation_fn: tanh
    log_std_init: -1.6
n_envs: 2
vec_env: auto            # subproc when n_envs > 1; dummy: all envs in one process
total_timesteps: 98304
seed: 0
eval_freq: 32768
eval_episodes: 5
checkpoint_freq: 32768
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
device: cpu
torch_threads: 1
baseline:
  budget: 96
  popsize: 8
  sigma0: 0.5
  episode_steps: 200
  episodes_per_candidate: 2
  eval_episodes: 5
  n_workers: 2
init_action: [-0.9988422393798828, 0.07229720801115036, -0.012884480878710747, -0.8307738900184631, 0.0, -0.8223575949668884]
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
