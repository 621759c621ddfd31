# Issue 11, item 2: the default config (make train's) over 10 training seeds.
# snake sweep configs/sweeps/make_train_seeds.yaml --max-concurrent 2
name: make_train_seeds
base: configs/forward_ppo.yaml
grid:
  seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
episodes: 10
