# The arm's RHONN with an extended-state observer at 200 rad/s (beside the paper's set):
# tanh sigmoids, observer + bias weight with all poles at -200, (s + 200)^3; control unchanged.
# Why: docs/controllers/rhonn.md#rhonn_fast; results: docs/results/sensors.md
defaults:
  - rhonn_schema
  - _self_
observer_gain: [600.0, 120000.0]   # K_o: 3 wo, 3 wo^2, wo = 200
gamma1: 8.0e6                      # wo^3
kappa1: 1.0e-12                    # kappa1 * gamma1 = 8e-6 1/s
rhonn:
  alpha: 2.0
  beta: 2.0
  eps: -1.0
