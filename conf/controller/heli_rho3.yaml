# Helicopter yaw rig, tail-rotor lag kept (relative degree 3): one setting, three rigs.
# Extended-state design: observer + bias weight, four poles at -130 rad/s; error poles -10;
# g_init between the light and heavy rigs' g; bias neuron only (richer nets drift under
# quantization); leakage kappa1 gamma1 = 0.01 1/s.
# Why: docs/controllers/rhonn.md#heli_rho3; results: docs/results/rig.md (rig_presets)
defaults:
  - rhonn_schema
  - _self_
observer_gain: [520.0, 101400.0, 8788000.0]   # K_o: 4 wo, 6 wo^2, 4 wo^3, wo = 130
control_gain: [1000.0, 300.0, 30.0]           # K_c: wc^3, 3 wc^2, 3 wc, wc = 10
gamma1: 2.8561e8                              # wo^4
gamma2: 0.0                                   # no adaptation of g
kappa1: 3.5e-11                               # leakage rate kappa1 * gamma1 = 0.01 1/s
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
