# Helicopter yaw rig, tail-rotor lag kept: relative degree 3 (plant.relative_degree=3).
# ONE setting for the three variants heli_yaw_light / heli_yaw / heli_yaw_heavy, whose
# normal-form input gain g = L/(J tau) is 75 / 25 / 7.5 rad s^-3 N^-1 (10x apart).
#   python experiments/run.py -m experiment=heli_course \
#       plant=heli_yaw_light,heli_yaw,heli_yaw_heavy recording=off
# Design (tuning sweep in the issue-3 report):
# - The adaptive law with the bias neuron is an extended-state observer: f_hat = W1^T z
#   integrates the output error at gain gamma1 |z|^2 = gamma1. Observer (15) plus that
#   integrator have all four poles at -wo, wo = 130 rad/s:
#   (s + wo)^4 -> K_o = [4 wo, 6 wo^2, 4 wo^3], gamma1 = wo^4.
# - Controller (25): error poles at -wc, wc = 10 rad/s: (s + wc)^3 -> K_c = [wc^3, 3 wc^2, 3 wc].
# - g_init = 40 (between the light 75 and heavy 7.5, nearer the light: measured on
#   heli_course, an under-estimated g raises the loop gain and bangs the light rig's
#   thrust (g_init 15: 4.6 deg RMS, 71 % saturated); an over-estimated one slows the
#   heavy rig (g_init 55: 2.6 deg, 10 % saturated)). gamma2 = 0 keeps W2^T z = g_init.
# - Regressor: the bias term only (terms [[0, 0, 0]]). The 10-term order-2 regressor
#   and the adaptation of g track as well with the ideal sensor, but their weights drift
#   under encoder quantization (0.81 deg with beta = 0.1; with beta = 2 the run diverges at
#   3.0 s; gamma2 = 1e6: 6.2 deg; README); the bias-only net does not.
# - Leakage: kappa1 * gamma1 = 0.01 1/s (a 100 s time constant). The printed-style
#   kappa1 = 1e-4 would leak at 3e4 1/s and erase the integral action.
defaults:
  - rhonn_schema
  - _self_
observer_gain: [520.0, 101400.0, 8788000.0]   # K_o: 4 wo, 6 wo^2, 4 wo^3, wo = 130
control_gain: [1000.0, 300.0, 30.0]           # K_c: wc^3, 3 wc^2, 3 wc, wc = 10
gamma1: 2.8561e8                              # wo^4
gamma2: 0.0                                   # no adaptation of g (see above)
kappa1: 3.5e-11                               # leakage rate kappa1 * gamma1 = 0.01 1/s
kappa2: 0.0
g_min: 5.0                                    # below the heavy rig's g = 7.5
g_init: 40.0
rhonn:
  alpha: 2.0                                  # eq. (10): tanh, so z(0) = [1] exactly
  beta: 2.0
  eps: -1.0
  terms: [[0, 0, 0]]                          # bias neuron only (see above)
supervisor:
  enabled: false                              # measured: never active at these errors
  f_upper: 1000.0                             # |y'''| bound: (L/J)(c/J + 1/tau) 10 N + d/(J tau)
  g_lower: 7.5                                # heavy rig: L/(J tau) = 0.75/(0.4 0.25)
