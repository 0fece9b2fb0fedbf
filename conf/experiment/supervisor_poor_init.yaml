# @package _global_
# Where the supervisor helps: the paper's disturbed arm, started from poor initial
# weights (W2^T z(0) = 30 where the true g is 2: the first controls are 15x too weak).
# A RHONN experiment (it sets the RHONN's g_init); experiments/compare.py runs the same
# case for every controller by setting each one's prior of g (its `nominal_gain`).
#   python experiments/run.py experiment=supervisor_poor_init
#   python experiments/run.py experiment=supervisor_poor_init controller.supervisor.enabled=false
name: supervisor_poor_init
defaults:
  - override /controller: rhonn_supervised
  - override /disturbance: sine
controller:
  g_init: 30.0
