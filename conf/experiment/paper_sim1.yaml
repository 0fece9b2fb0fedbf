# @package _global_
# Paper, simulation 1, nominal: y_d = sin t, no disturbance, no supervisor.
#   python experiments/run.py experiment=paper_sim1
name: paper_sim1
defaults:
  - override /disturbance: none
