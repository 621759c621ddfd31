# Issue 11/12: the scripted gait of every shape family -- CMA-ES over one constant action
# (`snake baseline`, the base's baseline section: 128 evaluations of 2 full episodes), one
# search process per trial, the tuned gait evaluated on the same 10 episodes as seed 0's
# policies (reset seeds 10000-10009). The families sweep's policies are compared with these.
name: scripted
base: configs/forward_ppo.yaml
run: baseline
grid:
  env_kwargs.shape: [serpenoid, sidewinding, rolling, bezier, modes]
overrides:
  init_action: null   # the base's warm start is serpenoid's gait (a baseline does not use it)
episodes: 10
