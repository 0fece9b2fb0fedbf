# heli_rhonn for a noisy sensor (sensor=cheap): slow observer as the noise filter, fast
# control poles, wider supervisor band; found by a search that is not in the suite (no study).
# Why: docs/controllers/rhonn.md#heli_rhonn_noisy; results: docs/results/heli_rhonn.md
defaults:
  - heli_rhonn
  - _self_
observer_gain: [68.3, 1533.12, 13149.18]      # (s + 17.6)(s + 13.5)(s + 4.2)(s + 33): s^4 + 68.3 s^3 + ...
control_gain: [74088.0, 5334.0, 127.0]        # (s + 49)(s + 42)(s + 36)
gamma1: 32931.36                              # 17.6 x 13.5 x 4.2 x 33
kappa1: 3.03662e-07                           # kappa1 Gamma1 = 0.01 1/s
g_init: 26.6
supervisor:
  a: 0.12                                     # 6.9 deg
  m_e: 0.2                                    # 11.5 deg
