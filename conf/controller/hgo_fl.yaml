# High-gain observer + feedback linearization on a fixed nominal model (the RHONN's law
# without learning, rhonn_mj.control.hgo_fl), the arm's setting: the schema's defaults
# (rhonn_mj.control.hgo_fl.HGOFLConfig).
#   python experiments/run.py experiment=paper_sim1_disturbed controller=hgo_fl
# Tuning rule: the RHONN preset's closed-loop poles (controller=rhonn), no retuning:
# - observer K_o = [400, 4e4]: poles at -200, double (the RHONN's observer_gain);
# - controller K_c = [2500, 100]: poles at -50, double (the RHONN's control_gain);
# - nominal model f0 = 0 (a model-free user knows no f), g0 = 2 (the known g_L, the
#   RHONN's g_init).
# Measured (ideal sensor, RMS tracking error from t = 5 s): paper_sim1 4.90 mrad,
# paper_sim1_disturbed 6.66 mrad (RHONN: 2.67, 2.74): what the learning of f buys.
defaults:
  - hgo_fl_schema
  - _self_
