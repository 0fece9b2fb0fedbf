# @package _global_
# Tuning of controller/pid on the single-link arm (paper_sim1_disturbed, encoder).
#   python experiments/tune.py -m tune=arm_pid hydra.sweeper.n_trials=8
# Search space and the preset's values: docs/presets.md#tunearm_pid
defaults:
  - override /experiment: paper_sim1_disturbed
  - override /controller: pid
  - override /sensor: encoder
tune:
  plants: [single_link_arm]
  seeds: [0]
hydra:
  sweeper:
    params:
      controller.bandwidth: interval(10, 150)                       # omega [rad/s]
      controller.derivative_filter: tag(log, interval(50, 800))     # N [rad/s]
