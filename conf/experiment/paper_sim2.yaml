# @package _global_
# Paper, simulation 2: d(t) = 4 sin 10t with the supervisor, the default (docs/results/arm.md)
name: paper_sim2
defaults:
  - override /controller: rhonn_supervised
  - override /disturbance: sine
