defaults:
  - rhonn_schema
  - _self_
observer_gain: [520.0, 101400.0, 8788000.0]   # K_o: 4 wo, 6 wo^2, 4 wo^3, wo = 130
control_gain: [1000.0, 300.0, 30.0]           # K_c: wc^3, 3 wc^2, 3 wc, wc = 10
gamma1: 2.8561e8                              # wo^4
gamma2: 1.0e6
kappa1: 3.5e-11
kappa2: 0.0
g_min: 5.0
g_init: 40.0
rhonn:
  alpha: 2.0
  beta: 2.0
  eps: -1.0
  order: 2
  bias: true
supervisor:
  enabled: false
