# @package _global_
# HGO-FL (fixed nominal model) on the helicopter yaw rig family: ONE setting for the
# light, nominal and heavy rigs, scored on heli_course: the equal-budget tuning of the
# comparison (experiments/equal_budget.py).
#   python experiments/tune.py -m tune=heli_hgo_fl hydra.sweeper.n_trials=8
# The preset's values (conf/controller/heli_hgo_fl.yaml): observer poles at -130, error
# poles at -10, g0 = 40.
defaults:
  - override /experiment: heli_course
  - override /controller: heli_hgo_fl
tune:
  plants: [heli_yaw_light, heli_yaw, heli_yaw_heavy]
  seeds: [0]
hydra:
  sweeper:
    params:
      controller.controller_bandwidth: interval(1, 20)                 # omega_c [rad/s]
      controller.observer_bandwidth: tag(log, interval(30, 300))       # omega_o [rad/s]
