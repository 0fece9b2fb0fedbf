# The arm's RHONN with the observer and the f-weights as fast as an extended-state
# observer at 200 rad/s (a preset beside the paper's tuned set, not a replacement):
# tanh sigmoids (eq. 10 with alpha = beta = 2, eps = -1, so z(0) = [1, 0, ...] and the
# bias weight acts as the extended state), the observer (15) plus the bias weight's
# integration with all three poles at -200 rad/s, (s + 200)^3 -> K_o = [600, 1.2e5],
# Gamma1 = 200^3 = 8e6, leakage kappa1 Gamma1 = 8e-6 1/s; the six order-2 terms and the
# adaptation of g (Gamma2 = 100) as in the paper's set; control poles unchanged (-50).
#   python experiments/run.py experiment=paper_sim1_disturbed controller=rhonn_fast
# Measured (that command; sensor=encoder, sensor=cheap): RMS 0.22 / 0.91 / 519 mrad;
# with the bias term alone (controller.rhonn.terms=[[0,0]] controller.gamma2=0) 0.50
# mrad ideal. Fast observers differentiate sensor noise: with the cheap sensor this
# setting bangs the torque between its limits (84 % saturated), see README.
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
