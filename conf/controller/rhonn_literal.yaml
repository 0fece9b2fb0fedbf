# The gains exactly as printed in section 4: one K = [300, 600] for the observer and
# the controller, Gamma1 = 1e4, Gamma2 = 1e3, kappa1 = kappa2 = 0.01.
#   python experiments/run.py experiment=paper_literal
defaults:
  - rhonn_schema
  - _self_
observer_gain: [300.0, 600.0]
control_gain: [300.0, 600.0]
gamma2: 1.0e3
kappa1: 0.01
kappa2: 0.01
