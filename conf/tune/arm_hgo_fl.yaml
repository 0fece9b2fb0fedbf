# @package _global_
# Tuning of controller/hgo_fl on the single-link arm (paper_sim1_disturbed, encoder).
#   python experiments/tune.py -m tune=arm_hgo_fl hydra.sweeper.n_trials=8
# Search space and the preset's values: docs/presets.md#tunearm_hgo_fl
defaults:
  - override /experiment: paper_sim1_disturbed
  - override /controller: hgo_fl
  - override /sensor: encoder
tune:
  plants: [single_link_arm]
  seeds: [0]
hydra:
  sweeper:
    params:
      controller.controller_bandwidth: interval(10, 150)               # omega_c [rad/s]
      controller.observer_bandwidth: tag(log, interval(50, 800))       # omega_o [rad/s]
