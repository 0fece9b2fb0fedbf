# Linear ADRC baseline with the arm's tuned values: the schema's defaults
# (rhonn_mj.control.adrc.ADRCConfig), rho = 2, nominal y'' = F + b0 u.
#   python experiments/run.py controller=adrc experiment=paper_sim1_disturbed
# Rule (Gao 2003, bandwidth parameterization): the same bandwidths as the RHONN arm preset.
# - Controller: tracking-error poles at -omega_c, omega_c = 50 (RHONN control poles):
#   K_c = [omega_c^2, 2 omega_c] = [2500, 100].
# - ESO: all three poles at -omega_o, omega_o = 200 (RHONN observer poles):
#   L = [3 omega_o, 3 omega_o^2, omega_o^3]; forward Euler at 1 ms (omega_o dt = 0.2;
#   the sampled nominal loop has spectral radius 0.96 there).
# - b0 = 2, the RHONN's g_init (the arm's g is 2).
# Measured (RMS tracking error, ideal / encoder sensor): paper_sim1 0.059 / 0.67 mrad,
# paper_sim1_disturbed 0.50 / 0.83 mrad; saturated 0.04 % of the steps (the start).
defaults:
  - adrc_schema
  - _self_
