# Issues 11 (item 3) and 12 (item 2): every action space learns SnakeForward with its own tuned
# PPO settings (configs/tuned/<family>.yaml, `make tune-configs`: one Optuna study per action
# space, the same budget for all), the policy starting at the family's scripted gait (joint
# space: SB3's initialisation) -- 5 seeds, 65 536 steps (item 3 allows 200k). Each policy is
# also evaluated on 5, 12 and 16 segments. families_warm.yaml runs the same with the default
# config's settings, families.yaml from SB3's start.
# Trials run family by family, rolling last: at its 1920 Hz a rolling trial costs about six
# of the others, so a session that cannot finish the sweep finishes every other family first
# (an interrupted sweep resumes: `snake sweep ... --resume`).
name: families_tuned
grid:
  family:
    - {env_kwargs.shape: serpenoid, base: configs/tuned/serpenoid.yaml}
    - {env_kwargs.shape: sidewinding, base: configs/tuned/sidewinding.yaml}
    - {env_kwargs.shape: bezier, base: configs/tuned/bezier.yaml}
    - {env_kwargs.shape: modes, base: configs/tuned/modes.yaml}
    - {env_kwargs.shape: joint, base: configs/tuned/joint.yaml}
    - {env_kwargs.shape: rolling, base: configs/tuned/rolling.yaml}
  seed: [0, 1, 2, 3, 4]
overrides:
  total_timesteps: 65536
  eval_freq: 16384
  checkpoint_freq: 16384
episodes: 10
transfer:
  n_segments: [5, 12, 16]
