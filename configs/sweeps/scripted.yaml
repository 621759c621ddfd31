# Issue 11/12: the scripted gait of every shape family -- CMA-ES over one constant action
# (`snake baseline`, the base's baseline section: 128 evaluations of 2 full episodes), one
# search process per trial, the tuned gait evaluated on the same 10 episodes as seed 0's
# policies (reset seeds 10000-10009). The families sweep's policies are compared with these.
name: scripted
base: configs/forward_ppo.yaml
run: baseline
grid:
  env_kwargs.shape: [serpenoid, sidewinding, rolling, bezier, modes]
  # CMA-ES's first step in the normalized [-1, 1] units, one search each, the family's gait the
  # one with the higher return on its own search episodes (agents/scripted.py). Neither step
  # suits every family (v7, 2026-12-24): at 0.5 the 13-parameter Bezier and 6-parameter modes
  # searches never beat their start in 128 evaluations (Bezier's best candidate returned 12.7
  # against the start's 68.7) while 0.2 found Bezier 0.565 m/s against the start's 0.368; at
  # 0.2 sidewinding stayed near its start (0.314 m/s) where 0.5 found 0.517 m/s.
  baseline.sigma0: [0.5, 0.2]
overrides:
  init_action: null   # the base's warm start is serpenoid's gait (a baseline does not use it)
episodes: 10
