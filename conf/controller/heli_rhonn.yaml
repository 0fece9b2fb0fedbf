defaults:
  - rhonn_schema
  - _self_
# The paper's whole method on the helicopter yaw rig, tail-rotor lag kept (relative
# degree 3), for an encoder-class sensor (sensor=encoder: 2 pi / 16384 quantization,
# no noise): RHONN observer (15) with the order-2 network, both weight vectors adapted
# (17), the control law (25), the supervisor (30)-(38), and the robust modifications of
# the adaptive law (controller.robust). ONE setting for heli_yaw_light / heli_yaw /
# heli_yaw_heavy (g = L/(J tau) = 75 / 25 / 7.5 rad s^-3 N^-1):
#   python experiments/run.py -m experiment=heli_course controller=heli_rhonn sensor=encoder \
#       plant=heli_yaw_light,heli_yaw,heli_yaw_heavy recording=off hydra.sweep.dir=DIR
# For sensor=cheap use heli_rhonn_noisy.yaml (same method, sized for that sensor).
#
# Observer and controller: the bias weight of W1 with Gamma1 = wo^3 wb is the extended
# state of an extended-state observer; observer (15) plus that integrator have poles
# (s + 125)^3 (s + 87.5), control error poles at -11 rad/s, g_init = 36 (light 75,
# heavy 7.5). Measured on heli_course with the encoder (RMS deg light / nominal /
# heavy, thrust saturated): heli_rho3's (s + 130)^4, -10, g_init 40 gives 0.164 / 0.140 /
# 0.277 but saturates the light rig's thrust 3.2 % of the time (every encoder count
# kicks the fast extended state); a slower bias pole filters the kicks, a lower g_init
# speeds up the heavy rig, and g_init must stay >= ~35 for the inertia-0.05 rig (g = 100;
# g_init 30: 3.0 deg, 47 % saturated). From a grid of 50 (wo 100-130, wb/wo 0.5-1,
# wc 8-12, g_init 30-50): 0.100 / 0.116 / 0.274, saturated 1.5 / 0.2 / 0.1 %.
observer_gain: [462.5, 79687.5, 6054687.5]    # K_o of (s + 125)^3 (s + 87.5): 3 wo + wb, ...
control_gain: [1331.0, 363.0, 33.0]           # K_c: wc^3, 3 wc^2, 3 wc, wc = 11
gamma1: 1.708984375e8                        # wo^3 wb
kappa1: 5.8514e-11                            # sigma-modification of W1: kappa1 Gamma1 = 0.01 1/s
# W2 adapted, Gamma2 = 1e7. No value of Gamma2 makes (17) learn g on this rig: with the
# ideal sensor and dead_zone 0, over heli_course, Gamma2 = 1e6: 2.11 / 0.093 / 0.131 deg;
# 1e7: 0.203 / 0.069 / 0.032 (g_hat 36 -> 56 / 14 / 7.2, true 75 / 25 / 7.5); 1e8: 1.42 /
# 0.18 / 0.051; and over 300 s (heli_course_long, 1e7) g_hat keeps moving at every gust,
# through the true g and on (its 5 s median at 300 s: light 59, |W1| at its bound, 2.5
# deg; nominal 15; heavy 5.8).
# With the encoder the dead zone (below) holds W2 where it starts, so Gamma2 only sets
# how far an excursion of |y~| above the dead zone moves g_hat; 1e7 is the value that
# did best in that clean case.
gamma2: 1.0e7
kappa2: 0.0
g_min: 5.0                                    # guard on W2^T z, below the heavy rig's 7.5
g_init: 36.0
# Regressor: every product of order <= 2 of the sigmoids of the three observer states,
# with bias (10 terms). The sigmoid is a tanh of amplitude 0.1 (eq. 10 with
# alpha = 0.2, beta = 2, eps = -0.1: S(x) = 0.1 tanh(x)), so z(0) = [1, 0, ..., 0] and a
# term of degree d adapts at 0.1^(2d) of the bias weight's rate: the bias stays the fast
# extended state, the products learn slowly. With amplitude 1 (the tanh itself) the
# products adapt as fast as the bias and the network misbehaves even with the ideal
# sensor (dead_zone 0: 2.91 / 0.75 / 0.14 deg, supervisor on 59 % on the light rig).
rhonn:                                        # order 2 with bias: the schema's defaults
  alpha: 0.2
  beta: 2.0
  eps: -0.1
# Supervisor (eq. 30-38) with bounds from the rig's physics over the presets' span
# (J 0.1-0.4 kg m^2, c/J = 1 1/s, tau 0.10-0.25 s, L = 0.75 m, |T| <= 10 N, disturbance
# 1.5 N m reaction + 1 N m gusts + 3 x 0.15 N m turbulence = 2.95 N m):
# y''' = f + g u with f = -(c/J) y'' - g T + d'/J (T the thrust, the lag's state), so
#   |f| <= (c/J) |y''|max + g_max T_max + |d'|max / J, on the light rig (J = 0.1, tau = 0.1):
#   |y''| <= (L T_max + c |y'|max + F_c + 2.95) / J = (7.5 + 0.2 + 0.02 + 2.95) / 0.1 = 107
#     (|y'| <= 2 rad/s, over twice the course's 0.86 rad/s),
#   g_max T_max = 75 x 10 = 750, gusts |d'| <= pi x 1 N m / 1 s = 3.1 N m/s, turbulence
#   (held per 1 ms step) 3 sigma of its rate: 3 x 0.15 sqrt(2 x 0.001 / 0.3) / 0.001 = 37 N m/s:
#   (3.1 + 37) / 0.1 = 400;  f^U = 107 + 750 + 400 = 1257 -> 1300 rad/s^3.
#   g_L = L / (J tau) of the heavy rig = 0.75 / (0.4 x 0.25) = 7.5 rad s^-3 N^-1.
# Why the arm's supervisor settings were active 99 % of the time on the light rig
# (README: 4.7 deg at seeds 1 and 2): the start transient (W1 = 0 against the 1.5 N m
# reaction torque; heli_rho3 on the light rig, metrics.t_start=0, seeds 0-3: 1.31 / 1.54 /
# 1.63 / 1.38 deg) crosses a = 25 mrad (1.43 deg) at seeds 1 and 2; then u_s = (f^U + ...)/g_L + |u_mn| ~ 150 N, 15 times
# the thrust range, behind a 10 mrad boundary layer measured along P1 B / |P1 B|, whose
# e3 component (0.04 with Q1 = diag(K_c[0], 1, 1)) carries the model-free observer's
# estimate of y'' (1-3 rad/s^2 of encoder quantization noise): the sampled layer's loop
# gain 0.04 g 150 N / 0.01 is 5e3-5e4 1/s, so sgn(s) follows the noise, the thrust
# bangs +-10 N with a duty cycle that no longer holds the reaction torque, and the
# error walks out to 100 mrad and stays above a. The fix, each value measured
# (g_init = 75 on the heavy rig, inertia 0.05 on heli_yaw, the three rigs):
supervisor:
  enabled: true
  f_upper: 1300.0                             # f^U [rad s^-3], derived above
  g_lower: 7.5                                # g_L [rad s^-3 N^-1], derived above
  # Q1 = diag(1000, 100, 1): s ~ e3 + 11.2 e2 + 16.4 e1 (roots -1.7, -9.4 rad/s),
  # p = P1 B / |P1 B| = [0.825, 0.562, 0.050]: the direction whose supervisor-only loop
  # e''' = -g k p^T e stays stable over the widest gain range (g k > 29, i.e. down to the
  # heavy rig's g with k = 4); the default diag(K_c[0], 1, 1) needs g k > 120 and is
  # poorly damped on the heavy rig.
  q1: [1000.0, 100.0, 1.0]
  # Boundary layer phi = 10 (units of the normalized s, about rad of e1): inside it
  # u_s = I* (F / phi) s with F = (f^U + ...)/g_L + |u_mn| ~ 180 N, k = F/phi ~ 18 N,
  # so the fastest pole of the supervisor's loop, g k p3 (p3 = 0.050), is ~90 rad/s at
  # g = 100 (inertia 0.05), below the observer's poles, and ~7 rad/s on the heavy rig
  # (stable there: g k = 135 > 29). Measured, g_init = 75 on the heavy rig / inertia
  # 0.05, seeds 0-2: phi = 6: 2.87-3.20 / 0.24-0.32 deg RMS (supervisor on 55-58 / 3.4-3.6 %);
  # phi = 10: 3.41-3.42 / 0.25-0.30 deg (58-59 / 2.0-2.4 %). So phi = 6 does better on
  # the first case and no worse on the second; 10 is kept for the margin derived above
  # (at phi = 6 the supervisor's fastest pole at g = 100 is ~150 rad/s, above the bias
  # weight's 87.5), not for a measured gain. The RHONN observer's e (estimate: rhonn):
  # 3.5-4.0 deg on the first, no better.
  boundary_layer: 10.0
  # a = 2 deg: above the adaptive loop's worst error in normal operation, start
  # transient included (1.35 deg all-time max on the three rigs, encoder); M_e = 8 deg.
  a: 0.035
  m_e: 0.14
  # norm: output (|y_d - y|) and estimate: model_free (e2, e3 from xi), the schema's.
# Robust modifications (rhonn_mj.control.rhonn.controller.RobustConfig). Measured on
# heli_course with the encoder, each alone on the method above (supervisor on), RMS deg
# light / nominal / heavy, and over 300 s (heli_course_long, nominal rig) the 5 s median
# of g_hat at 35 s -> 300 s:
#   none                      2.12 / 2.97 / 4.44, supervisor on 43-87 %; g_hat 177 -> 152
#                             (g_hat 250 / 124 / 116 at 35 s, |W1| in the thousands): drift
#   dead zone 0.6 mrad        0.100 / 0.116 / 0.274; W2 and the products frozen, g_hat
#                             36 -> 36, |W1| median 70.4 -> 71.0: no drift
#     same, bias not exempt   4.1 deg everywhere: the extended state loses its integral action
#     dead zone 0.2 mrad (q/2) 1.08 / 2.03 / 3.72, g_hat 380 -> 276: drift (|y~| > q/2 is
#                             still mostly quantization)
#   projection M1 2000, M2 100 0.32 / 0.81 / 3.14: bounded, g_hat parked at the bound ~98
#   normalization nu = 1      0.16 / 1.18 / 1.85, g_hat 243 -> 123: drift;
#     nu = 100                0.104 / 0.128 / 1.14, g_hat 43 -> 62: slower drift
#   regressor filter 20 rad/s 1.94 / 2.54 / 4.88; z from x_hat_1 only 2.22 / 2.41 / 4.71:
#                             drift (it is W2's, driven by u y~, not by noise in z)
#   e-modification            kappa_e 2.5e-5 / 7e-4: 0.30 / 0.85 / 3.53, g_hat 171 -> 163;
#     x10                     0.19 / 0.22 / 1.72: bounded, g_hat biased to ~68
#   sigma-modification x1000  3.1 / 3.2 / 3.3, supervisor on 97-100 %, g_hat 92 -> 184:
#                             the leakage erases the extended state
# So the dead zone is what matters: the quantization noise in y~ is correlated with
# u (through the observer and the control law), so E[z u y~] != 0 and the gradient
# law integrates it; the dead zone stops the law where y~ can be explained by the
# sensor alone. Its rule: |y~| <= ||S||_1 q/2 + 4 ||S||_2 sigma, S the observer's
# output-error sensitivity (y~ = S n for a measurement error n; with these gains
# ||S||_1 = 2.77, ||S||_2 = 1.19), q the quantization step, sigma the noise std:
# encoder 2.77 x 0.19 mrad = 0.53 mrad (measured max of |y~|: 0.51). The controller
# computes it at build time (rhonn_mj/control/rhonn/dead_zone.py) from its own gains and
# the run's sensor group, times a margin of 1.1: 0.58 mrad for sensor=encoder, 35.5 mrad
# for sensor=cheap, 0 (off) for sensor=ideal. The margin was measured: 1.0, 1.1 and 1.25
# give the same encoder numbers to the last digit (|y~| never reaches the width); for
# heli_rhonn_noisy with sensor=cheap, seeds 0 and 1, light rig 1.44 / 1.67 deg at 1.05,
# 1.47 / 1.65 at 1.1, 1.45 / 0.91 at 1.2, nominal and heavy unchanged over 1.05-2.0,
# while 0.9 diverges (heavy, seed 0: 42 deg), 1.3 and 1.5 lose the light rig at seed 0
# (7.1, 110 deg) and 2.0 gives 17 deg (light): no divergence at the margins tried in
# 1.05-1.2, the light rig's number jumping with the width (it follows the start's one jump of g_hat;
# heli_rhonn_noisy.yaml), and 1.1 a round value inside that range.
# (The table above was taken with the width written as 0.6 mrad: the same runs. To
# rerun a row with a fixed width, pass controller.robust.dead_zone_margin=null with
# controller.robust.dead_zone=...)
# The price, stated plainly: with this observer a model error moves y~ by micro-radians
# (the extended state absorbs it within ~30 ms), far below q, so with the encoder the
# weights other than the bias stay where they start (adapting 0 % of the time on every
# heli_course case, g_init 10x off included); with sensor=ideal and dead_zone 0 they
# do adapt, but g_hat drifts through the true g and on (figure, docs/figures/heli_rhonn).
# The projection is kept as the bound that holds whatever the dead zone (inactive
# here); normalization, regressor filter and e-modification are off: alone they slow
# the drift at best, and inside the dead zone they do nothing.
robust:
  dead_zone_margin: 1.1                       # sized from the sensor by the rule above, x 1.1
  sensor_quantization: ${sensor.quantization} # the run's sensor: encoder 0.53 x 1.1 = 0.58 mrad
  sensor_noise_std: ${sensor.noise_std}
  exempt_bias: true                           # W1's bias is the extended state (integral action)
  # projection: ball, the schema's (the smooth Lavretsky-Wise operator: same numbers here)
  projection_w1: 2500.0                       # |W1^T z| <= f^U + (M2 - g_L) 10 N = 2225; |z| <= 1.02
  projection_w2: 100.0                        # g_hat <= 100 = L/(J tau) at J = 0.05, tau = 0.15
