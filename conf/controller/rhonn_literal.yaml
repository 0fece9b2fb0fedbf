# The gains exactly as printed in section 4: one K for observer and controller.
# Why: docs/controllers/rhonn.md#rhonn_literal; results: docs/results/arm.md
defaults:
  - rhonn_schema
  - _self_
observer_gain: [300.0, 600.0]
control_gain: [300.0, 600.0]
gamma2: 1.0e3
kappa1: 0.01
kappa2: 0.01
