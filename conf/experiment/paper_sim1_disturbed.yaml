# @package _global_
# Paper, simulation 1 with d(t) = 4 sin 10t, no supervisor.
#   python experiments/run.py experiment=paper_sim1_disturbed
name: paper_sim1_disturbed
defaults:
  - override /disturbance: sine
