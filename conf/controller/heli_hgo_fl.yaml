# HGO + feedback linearization on a fixed model, yaw rig (rho = 3): heli_rho3's poles.
# Why: docs/controllers/baselines.md#heli_hgo_fl; results: docs/results/comparison.md
defaults:
  - hgo_fl_schema
  - _self_
observer_gain: [390.0, 50700.0, 2197000.0]   # K_o: 3 wo, 3 wo^2, wo^3, wo = 130
control_gain: [1000.0, 300.0, 30.0]          # K_c: wc^3, 3 wc^2, 3 wc, wc = 10
g0: 40.0
