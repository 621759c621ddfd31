# SAC on SnakeForward-v7 with the serpenoid gait family (off-policy; one env, one gradient
# step per env step, so much slower per timestep than PPO on CPU).
env_id: snake_env:SnakeForward-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
algo: SAC
policy: MlpPolicy
algo_kwargs:
  buffer_size: 100000
  learning_starts: 1000
  batch_size: 256
  learning_rate: 0.0003
  gamma: 0.99
  tau: 0.005
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  policy_kwargs:
    net_arch: [128, 128]
    activation_fn: relu
n_envs: 1
vec_env: auto            # subproc when n_envs > 1; dummy: all envs in one process
total_timesteps: 50000
seed: 0
eval_freq: 5000
eval_episodes: 3
checkpoint_freq: 10000
normalize: {norm_obs: true, norm_reward: false}
device: cpu
torch_threads: 1
baseline:
  budget: 96
  popsize: 8
  sigma0: 0.5
  episode_steps: 200
  episodes_per_candidate: 1
  eval_episodes: 5
  n_workers: 2
init_action: null          # the policy starts at stable-baselines3's initialisation (see forward_ppo.yaml)
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
