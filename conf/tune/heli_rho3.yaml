# @package _global_
# Tuning of controller/heli_rho3 on the yaw rig family (heli_course, three rigs).
#   python experiments/tune.py -m tune=heli_rho3 hydra.sweeper.n_trials=8
# Search space and the preset's values: docs/presets.md#tuneheli_rho3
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
