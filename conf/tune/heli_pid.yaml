# @package _global_
# Tuning of controller/heli_pid on the yaw rig family (heli_course, three rigs).
#   python experiments/tune.py -m tune=heli_pid hydra.sweeper.n_trials=8
# Search space and the preset's values: docs/presets.md#tuneheli_pid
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
