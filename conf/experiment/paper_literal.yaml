# @package _global_
# The gains exactly as printed in section 4: one K = [300, 600] for the observer and
# the controller, Gamma1 = 1e4, Gamma2 = 1e3, kappa1 = kappa2 = 0.01, no disturbance.
#   python experiments/run.py experiment=paper_literal
name: paper_literal
defaults:
  - override /controller: rhonn_literal
  - override /disturbance: none
