# @package _global_
# Tuning of controller/adrc on the single-link arm (paper_sim1_disturbed, encoder).
#   python experiments/tune.py -m tune=arm_adrc hydra.sweeper.n_trials=8
# Search space and the preset's values: docs/presets.md#tunearm_adrc
defaults:
  - override /experiment: paper_sim1_disturbed
  - override /controller: adrc
  - override /sensor: encoder
tune:
  plants: [single_link_arm]
  seeds: [0]
hydra:
  sweeper:
    params:
      controller.controller_bandwidth: interval(10, 150)               # omega_c [rad/s]
      controller.observer_bandwidth: tag(log, interval(50, 800))       # omega_o [rad/s]
