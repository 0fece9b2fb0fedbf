# @package _global_
# The paper's RHONN (controller/rhonn) on the single-link arm under d = 4 sin 10t
# (paper_sim1_disturbed), seen through the encoder: the equal-budget tuning of the
# comparison (experiments/equal_budget.py; the arm family's presets share the ranges of
# the settings that mean the same: the poles of the tracking error and of the observer).
#   python experiments/tune.py -m tune=arm_rhonn hydra.sweeper.n_trials=8
# The preset's values: observer poles at -200 (double), error poles at -50 (double),
# gamma1 = 1e4. The RHONN has a third design setting, the adaptation gain gamma1.
defaults:
  - override /experiment: paper_sim1_disturbed
  - override /controller: rhonn
  - override /sensor: encoder
tune:
  plants: [single_link_arm]
  seeds: [0]
hydra:
  sweeper:
    params:
      controller.controller_bandwidth: interval(10, 150)               # omega_c [rad/s]
      controller.observer_bandwidth: tag(log, interval(50, 800))       # omega_o [rad/s]
      controller.gamma1: tag(log, interval(1.0e3, 1.0e9))              # Gamma1 of eq. (17)
