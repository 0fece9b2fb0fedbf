# High-gain observer + feedback linearization on a fixed nominal model, helicopter yaw
# rig with the tail-rotor lag kept: relative degree 3 (plant.relative_degree=3). ONE
# setting for the three variants heli_yaw_light / heli_yaw / heli_yaw_heavy.
#   python experiments/run.py -m experiment=heli_course controller=heli_hgo_fl \
#       plant=heli_yaw_light,heli_yaw,heli_yaw_heavy recording=off
# Tuning rule: the closed-loop poles of the RHONN preset heli_rho3, no retuning:
# - observer K_o: the three observer states with all poles at -wo, wo = 130 rad/s,
#   (s + wo)^3 -> [3 wo, 3 wo^2, wo^3] (heli_rho3 puts four poles there, its observer
#   plus the bias neuron's integrator; this observer has no integrator);
# - controller K_c: error poles at -wc, wc = 10 rad/s, (s + wc)^3 -> [wc^3, 3 wc^2, 3 wc];
# - nominal model f0 = 0 (the schema's: a model-free user knows no f), g0 = 40 (the
#   RHONN's g_init; true L/(J tau) is 75 / 25 / 7.5).
# What the missing integral action costs (measured, heli_course, RMS from t = 3 s): the
# rig's constant 1.5 N m main-rotor reaction torque holds 2 N of tail thrust that f0 = 0
# does not know, a constant model error g0 u = 80 rad/s^3 at the last state that only
# K_c resists: 8.47 / 8.50 / 8.63 deg RMS on light / nominal / heavy (heli_rho3, whose
# bias neuron integrates it away: 0.105 / 0.127 / 0.273 deg). Without the offset
# (disturbance.offset=0) 1.36 / 1.53 / 2.12 deg; without any disturbance 0.24 / 0.44 /
# 0.90 deg (the unknown f and the error in g alone).
defaults:
  - hgo_fl_schema
  - _self_
observer_gain: [390.0, 50700.0, 2197000.0]   # K_o: 3 wo, 3 wo^2, wo^3, wo = 130
control_gain: [1000.0, 300.0, 30.0]          # K_c: wc^3, 3 wc^2, 3 wc, wc = 10
g0: 40.0
