# Linear ADRC on the yaw rig (rho = 3): heli_rho3's bandwidths and g_init, three rigs.
# Why: docs/controllers/baselines.md#heli_adrc; results: docs/results/comparison.md
defaults:
  - adrc_schema
  - _self_
controller_bandwidth: 10.0   # omega_c [rad/s]
observer_bandwidth: 130.0    # omega_o [rad/s]
b0: 40.0                     # between the light 75 and the heavy 7.5 (rad s^-3 N^-1)
