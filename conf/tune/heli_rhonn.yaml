# @package _global_
# The RHONN with the order-2 regressor (controller/heli_rhonn) on the helicopter yaw rig
# family: the adaptation of g and its prior, one setting for the three rigs, heli_course.
#   python experiments/tune.py -m tune=heli_rhonn hydra.sweeper.n_trials=8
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
