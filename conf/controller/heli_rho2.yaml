# Helicopter yaw rig, tail-rotor lag ignored: relative degree 2 (plant.relative_degree=2).
# ONE setting for the three variants heli_yaw_light / heli_yaw / heli_yaw_heavy, whose
# input gain g = L/J is 7.5 / 3.75 / 1.875 rad s^-2 N^-1; the 0.10-0.25 s tail lag is
# unmodelled dynamics here.
#   python experiments/run.py -m experiment=heli_course controller=heli_rho2 \
#       plant.relative_degree=2 plant=heli_yaw_light,heli_yaw,heli_yaw_heavy recording=off
# Design (measured on heli_course with the commands above, plus the override shown):
# - The bias neuron's weight is an extended state: observer (15) plus f_hat have all
#   three poles at -wo, wo = 250 rad/s: (s + wo)^3 -> K_o = [3 wo, 3 wo^2], gamma1 = wo^3.
#   Everything the model lacks, the lag included, lands in f_hat, so the observer must be
#   fast; wo = 250 is 0.25 per 1 ms step, still well inside forward-Euler stability.
# - Controller (25): slow error poles at -wc, wc = 1 rad/s: K_c = [wc^2, 2 wc]; the
#   tracking comes from y_d'' and f_hat. Faster feedback, wc = 3
#   (controller.control_gain=[9.0,6.0]), helps the light and nominal rigs (0.22, 0.29 deg
#   RMS) but bangs the heavy rig's thrust against its limit (3.6 deg, 16 % saturated).
# - g_init = 5 (light 7.5, heavy 1.875), gamma2 = 0.
# - Regressor: the bias term only; see heli_rho3.yaml for why (drift under quantization).
# - Leakage: kappa1 * gamma1 = 0.01 1/s; ten times that (controller.kappa1=6.4e-9) costs
#   0.4 deg RMS on the nominal rig (0.91 vs 0.50): f_hat holds the whole reaction
#   torque, d/J, and the leak pulls it toward zero.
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
