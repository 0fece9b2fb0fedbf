# @package _global_
# Tune the example PD (the compiled one) on the arm under d = 4 sin 10t, seen through
# the encoder, with the suite's tuner (Optuna TPE):
#   python experiments/tune.py -m --config-dir examples/pd_controller/conf tune=arm_pd \
#       hydra.sweeper.n_trials=8
defaults:
  - override /experiment: paper_sim1_disturbed
  - override /controller: pd_numba
  - override /sensor: encoder
tune:
  plants: [single_link_arm]
  seeds: [0]
hydra:
  sweeper:
    params:
      controller.bandwidth: interval(10, 90)                       # omega [rad/s]
      controller.derivative_filter: tag(log, interval(50, 800))    # N [rad/s]
