# @package _global_
# PID on the helicopter yaw rig family: ONE setting for the light, nominal and heavy rigs,
# scored on heli_course: the equal-budget tuning of the comparison
# (experiments/equal_budget.py).
#   python experiments/tune.py -m tune=heli_pid hydra.sweeper.n_trials=8
# The preset's values (conf/controller/heli_pid.yaml): bandwidth 3, derivative filter 250.
defaults:
  - override /experiment: heli_course
  - override /controller: heli_pid
tune:
  plants: [heli_yaw_light, heli_yaw, heli_yaw_heavy]
  seeds: [0]
hydra:
  sweeper:
    params:
      controller.bandwidth: interval(1, 20)                            # omega [rad/s]
      controller.derivative_filter: tag(log, interval(30, 300))        # N [rad/s]
