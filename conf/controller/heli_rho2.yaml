# Helicopter yaw rig, tail-rotor lag ignored (relative degree 2): one setting, three rigs.
# Extended-state design: observer + bias weight poles at -250 rad/s, slow error poles -1,
# g_init between the light and heavy rigs' L/J, bias neuron only, no adaptation of g.
# Why: docs/controllers/rhonn.md#heli_rho2; results: docs/results/rig.md (study rig_presets)
defaults:
  - rhonn_schema
  - _self_
observer_gain: [750.0, 187500.0]   # K_o: 3 wo, 3 wo^2, wo = 250
control_gain: [1.0, 2.0]           # K_c: wc^2, 2 wc, wc = 1
gamma1: 1.5625e7                   # wo^3
gamma2: 0.0                        # no adaptation of g
kappa1: 6.4e-10                    # leakage rate kappa1 * gamma1 = 0.01 1/s
kappa2: 0.0
g_min: 0.5
g_init: 5.0
rhonn:
  alpha: 2.0                       # eq. (10): tanh, so z(0) = [1] exactly
  beta: 2.0
  eps: -1.0
  terms: [[0, 0]]                  # bias neuron only
supervisor:
  enabled: false                   # measured: never active at these errors
  f_upper: 50.0                    # |y''| bound: (c/J) |x2| + F_c/J + |d|/J, light rig
  g_lower: 1.875                   # heavy rig: L/J = 0.75/0.4
