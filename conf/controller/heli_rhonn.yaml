# The paper's whole method on the yaw rig, lag kept, for the encoder: observer (15), order-2
# net, both weights adapted (17), law (25), supervisor (30)-(38), robust modifications.
# One setting for the three rigs; for sensor=cheap use heli_rhonn_noisy.
# Derivation: observer + bias weight poles (s + 125)^3 (s + 87.5), error poles -11 rad/s;
# sigmoid amplitude 0.1 so the bias weight is the fast extended state; supervisor bounds
# from the rig's physics; a dead zone sized from the sensor stops the drift of the weights.
# No study yet: its results page is typed by hand.
# Why: docs/controllers/rhonn.md#heli_rhonn; results: docs/results/heli_rhonn.md
defaults:
  - rhonn_schema
  - _self_
observer_gain: [462.5, 79687.5, 6054687.5]    # K_o of (s + 125)^3 (s + 87.5): 3 wo + wb, ...
control_gain: [1331.0, 363.0, 33.0]           # K_c: wc^3, 3 wc^2, 3 wc, wc = 11
gamma1: 1.708984375e8                        # wo^3 wb
kappa1: 5.8514e-11                            # sigma-modification of W1: kappa1 Gamma1 = 0.01 1/s
gamma2: 1.0e7                                 # best in the clean case; the dead zone holds W2
kappa2: 0.0
g_min: 5.0                                    # guard on W2^T z, below the heavy rig's 7.5
g_init: 36.0
rhonn:                                        # order 2 with bias: the schema's defaults
  alpha: 0.2
  beta: 2.0
  eps: -0.1
supervisor:
  enabled: true
  f_upper: 1300.0                             # f^U [rad s^-3], from the light rig's physics
  g_lower: 7.5                                # g_L [rad s^-3 N^-1], the heavy rig's L/(J tau)
  q1: [1000.0, 100.0, 1.0]                    # the widest stable gain range of the s-loop
  boundary_layer: 10.0                        # keeps the s-loop's fastest pole below the observer's
  a: 0.035                                    # 2 deg: above the adaptive loop's worst error
  m_e: 0.14                                   # 8 deg
robust:
  dead_zone_margin: 1.1                       # width from the sensor (dead_zone.py), x 1.1
  sensor_quantization: ${sensor.quantization} # the run's sensor: encoder 0.53 x 1.1 = 0.58 mrad
  sensor_noise_std: ${sensor.noise_std}
  exempt_bias: true                           # W1's bias is the extended state (integral action)
  projection_w1: 2500.0                       # |W1^T z| <= f^U + (M2 - g_L) 10 N = 2225; |z| <= 1.02
  projection_w2: 100.0                        # g_hat <= 100 = L/(J tau) at J = 0.05, tau = 0.15
