# Linear ADRC on the yaw rig for sensor=cheap: heli_rho3_noisy's poles, b0 as heli_adrc.
# Why: docs/controllers/baselines.md#heli_adrc_noisy; results: docs/results/comparison.md
defaults:
  - adrc_schema
  - _self_
controller_bandwidth: 5.0    # omega_c [rad/s]
observer_bandwidth: 50.0     # omega_o [rad/s]
b0: 40.0
