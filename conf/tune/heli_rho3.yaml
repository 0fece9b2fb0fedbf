# @package _global_
# The RHONN with the bias neuron (controller/heli_rho3) on the helicopter yaw rig family:
# ONE setting for the light, nominal and heavy rigs, scored on heli_course (35 s; errors
# from t = 3 s): the equal-budget tuning of the comparison (experiments/equal_budget.py;
# the rig family's presets share the ranges of the settings that mean the same).
#   python experiments/tune.py -m tune=heli_rho3 hydra.sweeper.n_trials=8
# The preset's values: an extended-state design, all four poles of observer + bias
# integrator at -130 (K_o = [4 wo, 6 wo^2, 4 wo^3], gamma1 = wo^4), error poles at -10.
# The search places the three observer poles at -observer_bandwidth (K_o = [3 w, 3 w^2,
# w^3]) and sets gamma1 on its own: the preset is near that space, not in it.
defaults:
  - override /experiment: heli_course
  - override /controller: heli_rho3
tune:
  plants: [heli_yaw_light, heli_yaw, heli_yaw_heavy]
  seeds: [0]
hydra:
  sweeper:
    params:
      controller.controller_bandwidth: interval(1, 20)                 # omega_c [rad/s]
      controller.observer_bandwidth: tag(log, interval(30, 300))       # omega_o [rad/s]
      controller.gamma1: tag(log, interval(1.0e6, 1.0e10))             # Gamma1 of eq. (17)
