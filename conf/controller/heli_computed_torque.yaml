# The ORACLE on the yaw rig (rho = 3), heli_rho3's error poles (docs/controllers/baselines.md)
defaults:
  - computed_torque_schema
  - _self_
control_gain: [1000.0, 300.0, 30.0]          # K_c: wc^3, 3 wc^2, 3 wc, wc = 10
