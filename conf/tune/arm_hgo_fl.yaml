# @package _global_
# HGO-FL (fixed nominal model) on the single-link arm under d = 4 sin 10t
# (paper_sim1_disturbed), seen through the encoder: the equal-budget tuning of the
# comparison (experiments/equal_budget.py).
#   python experiments/tune.py -m tune=arm_hgo_fl hydra.sweeper.n_trials=8
# The preset's values (the hgo_fl schema): observer poles at -200, error poles at -50.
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
