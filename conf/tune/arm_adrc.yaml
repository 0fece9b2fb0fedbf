# @package _global_
# ADRC on the single-link arm under d = 4 sin 10t (paper_sim1_disturbed), seen through the
# encoder: the equal-budget tuning of the comparison (experiments/equal_budget.py).
#   python experiments/tune.py -m tune=arm_adrc hydra.sweeper.n_trials=8
# The preset's values (the adrc schema): omega_c = 50, omega_o = 200, b0 = 2.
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
