# @package _global_
# PID on the single-link arm under d = 4 sin 10t (paper_sim1_disturbed), seen through the
# encoder (4096 counts/rev, 1 ms delay). The arm family has one plant; the encoder adds no
# noise, so one seed (add seeds with sensor=cheap, whose noise is drawn from the seed).
#   python experiments/tune.py -m tune=arm_pid hydra.sweeper.n_trials=8
# The preset's values (the pid schema): bandwidth 50 rad/s, derivative filter 200 rad/s.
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
