# heli_rho3 for a noisy sensor (sensor=cheap): the same design with slower poles, observer
# and integrator at -50 rad/s, control error at -5 rad/s (a fast observer differentiates noise).
# Why: docs/controllers/rhonn.md#heli_rho3_noisy; results: docs/results/sensors.md
defaults:
  - rhonn_schema
  - _self_
observer_gain: [200.0, 15000.0, 500000.0]      # K_o: 4 wo, 6 wo^2, 4 wo^3, wo = 50
control_gain: [125.0, 75.0, 15.0]             # K_c: wc^3, 3 wc^2, 3 wc, wc = 5
gamma1: 6.2500e+06                              # wo^4
gamma2: 0.0                                   # no adaptation of g
kappa1: 1.6000e-09                              # leakage rate kappa1 * gamma1 = 0.01 1/s
kappa2: 0.0
g_min: 5.0                                    # below the heavy rig's g = 7.5
g_init: 40.0
rhonn:
  alpha: 2.0                                  # eq. (10): tanh, so z(0) = [1] exactly
  beta: 2.0
  eps: -1.0
  terms: [[0, 0, 0]]                          # bias neuron only
supervisor:
  enabled: false                              # measured: never active at these errors
  f_upper: 1000.0                             # |y'''| bound: (L/J)(c/J + 1/tau) 10 N + d/(J tau)
  g_lower: 7.5                                # heavy rig: L/(J tau) = 0.75/(0.4 0.25)
