# @package _global_
# Paper, simulation 1 with d(t) = 4 sin 10t, no supervisor (docs/results/arm.md)
name: paper_sim1_disturbed
defaults:
  - override /disturbance: sine
