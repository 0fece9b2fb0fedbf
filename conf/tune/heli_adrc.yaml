# @package _global_
# ADRC on the helicopter yaw rig family: ONE setting for the light, nominal and heavy rigs
# (the comparison's rule), scored on heli_course (35 s; errors from t = 3 s).
#   python experiments/tune.py -m tune=heli_adrc hydra.sweeper.n_trials=8
# The preset's values (conf/controller/heli_adrc.yaml): omega_c = 10, omega_o = 130, b0 = 40.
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
