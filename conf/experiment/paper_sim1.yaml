# @package _global_
# Paper, simulation 1, nominal: y_d = sin t, no disturbance (docs/results/arm.md)
name: paper_sim1
defaults:
  - override /disturbance: none
