# The ORACLE on the helicopter yaw rig, tail-rotor lag kept: relative degree 3
# (plant.relative_degree=3; with 2 the truth channel refuses: the lagged actuator gives
# no rho = 2 normal form). Computed torque on the TRUE state [psi, psi', psi''] and TRUE
# f, g (disturbance and its rate included). A reference, not a competitor. ONE
# setting for heli_yaw_light / heli_yaw / heli_yaw_heavy.
#   python experiments/run.py -m experiment=heli_course controller=heli_computed_torque \
#       plant=heli_yaw_light,heli_yaw,heli_yaw_heavy recording=off
# Tuning rule: the controller poles of the RHONN preset heli_rho3: error poles at -10 rad/s,
# (s + 10)^3 -> K_c = [1000, 300, 30].
# Measured (heli_course, RMS from t = 3 s): 0.0069 / 0.0046 / 0.020 deg on light / nominal
# / heavy (heli_rho3: 0.105 / 0.127 / 0.273). The rest: friction stick-slip at velocity
# reversals (MuJoCo's soft frictionloss is not the ideal Coulomb model the truth uses)
# and, on the heavy rig, the thrust limit (3 % saturated). Cancelling the turbulence
# exactly makes the thrust command busy: 1800-4500 N/s total variation (heli_rho3: 12-46).
defaults:
  - computed_torque_schema
  - _self_
control_gain: [1000.0, 300.0, 30.0]          # K_c: wc^3, 3 wc^2, 3 wc, wc = 10
