# Issue 13 item 2: PPO on SnakePath (configs/path_ppo.yaml as shipped: the make-train settings,
# starting at the scripted forward gait, 49 152 steps), 3 seeds, 10 evaluation episodes each
# (success, lateral error, time to the end of the path). benchmarks/gaits/path_steering.py is the
# scripted yardstick.
name: path
base: configs/path_ppo.yaml
grid:
  seed: [0, 1, 2]
episodes: 10
