# @package _global_
# Tuning of controller/heli_rhonn (the adaptation of g and its prior) on the yaw rig family.
#   python experiments/tune.py -m tune=heli_rhonn hydra.sweeper.n_trials=8
# Search space and the preset's values: docs/presets.md#tuneheli_rhonn
defaults:
  - override /experiment: heli_course
  - override /controller: heli_rhonn
tune:
  plants: [heli_yaw_light, heli_yaw, heli_yaw_heavy]
  seeds: [0]
hydra:
  sweeper:
    params:
      controller.gamma2: tag(log, interval(1.0e4, 1.0e8))   # adaptation gain of W2 (g)
      controller.g_init: interval(10, 75)                   # W2^T z(0): the prior of g
