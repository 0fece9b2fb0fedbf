defaults:
  - heli_rhonn
  - _self_
# heli_rhonn.yaml (read it first) for a noisy sensor, sensor=cheap (5 mrad noise,
# 2 pi / 1024 quantization, 5 ms delay): the same method, with only what the sensor
# sizes changed, ONE setting for the three rigs:
#   python experiments/run.py -m experiment=heli_course controller=heli_rhonn_noisy sensor=cheap \
#       plant=heli_yaw_light,heli_yaw,heli_yaw_heavy recording=off hydra.sweep.dir=DIR
# heli_rhonn itself with sensor=cheap bangs the thrust (its 125 rad/s extended-state
# observer differentiates the noise: 40 / 39 / 40 deg RMS, thrust saturated 91 %).
#
# Observer: poles (s + 54)^3 (s + 20), the bias weight's (extended state's) pole the
# slow one; controller poles at -7 rad/s; g_init = 28. Chosen by a random search of
# about 260 settings (observer pole 25-80 rad/s, bias pole ratio 0.3-1.5, control pole 4-10,
# g_init 15-60) on the three rigs with sensor=cheap, minimizing the worst RMS: the best
# reach about 2.0 deg on the light or the heavy rig, never both below 1.5 (the light rig
# needs g_hat >= 30 to keep the noise from saturating its thrust, the heavy rig, g = 7.5,
# is sluggish with g_hat above 20; the adaptive law cannot move g_hat there, see below).
observer_gain: [182.0, 11988.0, 332424.0]     # (s + 54)^3 (s + 20): s^4 + 182 s^3 + ...
control_gain: [343.0, 147.0, 21.0]            # (s + 7)^3
gamma1: 3149280.0                             # 54^3 x 20
kappa1: 3.17532e-09                           # kappa1 Gamma1 = 0.01 1/s
g_init: 28.0
# The dead zone by heli_rhonn's rule, ||S||_1 q/2 + 4 ||S||_2 sigma with this observer's
# ||S||_1 = 2.62, ||S||_2 = 1.07: 2.62 x 3.07 mrad + 4 x 1.07 x 5 mrad = 29.4 -> 30 mrad.
# Measured: max |y~| 23-26 mrad on the three rigs; the weights other than the bias adapt
# 0 % of the time on heli_course and heli_course_long.
robust:
  dead_zone: 0.03
# The supervisor band above this loop's own errors with the noisy sensor (all-time
# max 4.3-6.6 deg on the three rigs): with heli_rhonn's a = 2 deg it engages on the
# noise-driven peaks, and its extra gain, on top of a light-rig loop already 2.7x
# over its design gain (g 75 vs g_hat 28), bangs the light rig's thrust (15 deg RMS,
# active 100 %; it helps the nominal and heavy rigs: 0.91 and 1.43 deg; measured with
# phi = 6). Neither a thicker layer (phi 10-20), nor the RHONN's estimate of e, nor
# Q1 = diag(1e4, 1e3, 1) kept the light rig below 2.8 deg. Here it is the safety net
# only. Measured (heli_course, sensor=cheap): 2.08 / 0.99 / 1.99 deg RMS, saturated
# 14 / 4 / 4 %, supervisor on 0 / 0 / 0.06 %: the 1.5 deg target is not reached on the
# light and heavy rigs (heli_rho3_noisy: 1.49 / 1.72 / 3.25).
supervisor:
  a: 0.12                                     # 6.9 deg
  m_e: 0.2                                    # 11.5 deg
