# PPO on SnakeForward-v7 with direct joint control (shape: joint): the action is
# 2*(n_segments-1) = 14 joint targets, so the policy is tied to this snake length (no
# `snake evaluate --n-segments`) and there is no scripted baseline (`snake baseline` refuses).
env_id: snake_env:SnakeForward-v7
env_kwargs:
  shape: joint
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
    net_arch: {pi: [128, 128], vf: [128, 128]}
    activation_fn: tanh
    log_std_init: -1.0
n_envs: 2
vec_env: auto            # subproc when n_envs > 1; dummy: all envs in one process
total_timesteps: 300000
seed: 0
eval_freq: 20000
eval_episodes: 3
checkpoint_freq: 20000
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
device: cpu
torch_threads: 1
init_action: null          # the policy starts at stable-baselines3's initialisation (see forward_ppo.yaml)
critic_warmup: 0          # env steps in which only the value function learns (PPO, A2C)
