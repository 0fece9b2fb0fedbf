# @package _global_
# Tuning of controller/heli_adrc on the yaw rig family (heli_course, three rigs).
#   python experiments/tune.py -m tune=heli_adrc hydra.sweeper.n_trials=8
# Search space and the preset's values: docs/presets.md#tuneheli_adrc
defaults:
  - override /experiment: heli_course
  - override /controller: heli_adrc
tune:
  plants: [heli_yaw_light, heli_yaw, heli_yaw_heavy]
  seeds: [0]               # the gusts' turbulence is drawn from the seed
hydra:
  sweeper:
    params:
      controller.controller_bandwidth: interval(1, 20)                 # omega_c [rad/s]
      controller.observer_bandwidth: tag(log, interval(30, 300))       # omega_o [rad/s]
