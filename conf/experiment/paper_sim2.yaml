# @package _global_
# Paper, simulation 2: d(t) = 4 sin 10t with the supervisory controller (the default).
#   python experiments/run.py experiment=paper_sim2
name: paper_sim2
defaults:
  - override /controller: rhonn_supervised
  - override /disturbance: sine
