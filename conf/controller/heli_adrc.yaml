# Linear ADRC baseline on the helicopter yaw rig, tail-rotor lag kept: rho = 3
# (plant.relative_degree 3, as heli_course has it). ONE setting for heli_yaw_light /
# heli_yaw / heli_yaw_heavy (g = L/(J tau) = 75 / 25 / 7.5 rad s^-3 N^-1):
#   python experiments/run.py -m experiment=heli_course controller=heli_adrc \
#       plant=heli_yaw_light,heli_yaw,heli_yaw_heavy sensor=ideal,encoder recording=off
# Rule (Gao 2003): the same bandwidths as the RHONN rho = 3 preset (heli_rho3.yaml).
# - Controller: tracking-error poles at -omega_c, omega_c = 10: K_c = [1000, 300, 30].
# - ESO: all four poles at -omega_o, omega_o = 130 (heli_rho3's observer-plus-integrator
#   poles): L = [4 wo, 6 wo^2, 4 wo^3, wo^4]; forward Euler at 1 ms (omega_o dt = 0.13).
# - b0 = 40, heli_rho3's g_init.
# heli_rho3 (bias neuron only, gamma2 = 0) is this same observer and law, so the two give
# the same errors (heli_course, ideal sensor: 0.105 / 0.127 / 0.274 deg RMS; heli_rho3's
# heavy rig 0.273).
# Encoder: 0.164 / 0.144 / 0.280 deg (3.3 / 1.6 / 0.6 % saturated). sensor=cheap: ~60 deg,
# 93 % saturated, as heli_rho3; the cheap sensor wants heli_rho3_noisy's slower poles
# (omega_c = 5, omega_o = 50 here: 1.51 / 1.76 / 3.31 deg).
defaults:
  - adrc_schema
  - _self_
controller_bandwidth: 10.0   # omega_c [rad/s]
observer_bandwidth: 130.0    # omega_o [rad/s]
b0: 40.0                     # between the light 75 and the heavy 7.5 (rad s^-3 N^-1)
