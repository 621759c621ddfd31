# PPO on SnakeGoal-v7 (reach a goal position) with the serpenoid gait family.
# Evaluation reports success_rate from info["is_success"].
env_id: snake_env:SnakeGoal-v7
env_kwargs:
  shape: serpenoid
  n_segments: 8
algo: PPO
policy: MlpPolicy
algo_kwargs:
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [64, 64], vf: [64, 64]}
    activation_fn: tanh
    log_std_init: -1.0
n_envs: 2
vec_env: auto            # subproc when n_envs > 1; dummy: all envs in one process
total_timesteps: 200000
seed: 0
eval_freq: 20000
eval_episodes: 5
checkpoint_freq: 20000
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
init_action: null          # the policy starts at stable-baselines3's initialisation (see forward_ppo.yaml)
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
