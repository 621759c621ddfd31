# Issue 11, item 6: the goal task, a shape family against joint space, 3 seeds each,
# configs/goal_ppo.yaml's settings and budget (200k steps), 20 evaluation episodes.
name: goal
base: configs/goal_ppo.yaml
grid:
  seed: [0, 1, 2]
  env_kwargs.shape: [serpenoid, joint]
episodes: 20
