# The ORACLE (rhonn_mj.control.oracle.computed_torque): computed torque on the TRUE state
# and the TRUE f, g (disturbance included), from the plant's truth channel. It reads no
# sensor. A reference for every table, not a competitor, and not a bound: a controller
# with faster error poles can track closer. The arm's setting: the
# schema's defaults (ComputedTorqueConfig).
#   python experiments/run.py experiment=paper_sim1_disturbed controller=computed_torque
# Tuning rule: the RHONN preset's controller poles (controller=rhonn): K_c = [2500, 100],
# poles at -50, double.
# Measured (RMS tracking error from t = 5 s): paper_sim1 and paper_sim1_disturbed both
# 0.0138 mrad (RHONN: 2.67, 2.74). What is left is MuJoCo's semi-implicit Euler
# (q_k+1 = q_k + h q'_k+1) against the reference: h/2 |y_d''| K_c[1]/K_c[0] = 2e-5 rad
# at most; f, g and the held disturbance are cancelled exactly.
defaults:
  - computed_torque_schema
  - _self_
