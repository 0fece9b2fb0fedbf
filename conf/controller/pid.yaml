# PID baseline with the arm's tuned values: the schema's defaults
# (rhonn_mj.control.pid.PIDConfig), on the arm's design model x'' = f + g u, b0 = 2.
#   python experiments/run.py controller=pid experiment=paper_sim1_disturbed
# Rule: the same closed-loop bandwidth as the RHONN arm preset (control poles at -50,
# observer at -200, g_init = 2). Every pole of b0/s^2 under the PID at -omega,
# (s + omega)^3: kd = 3 omega / b0, kp = 3 omega^2 / b0, ki = omega^3 / b0, omega = 50:
# kp = 3750, ki = 62500, kd = 75. Derivative filter N = 200 rad/s (the RHONN observer's
# bandwidth), on the measurement only (y_d' is exact), Tustin. Feedforward y_d''/b0.
# Anti-windup: back-calculation, kt = sqrt(ki/kd) = omega/sqrt(3) = 28.9 1/s
# (T_t = sqrt(T_i T_d), Astrom & Hagglund). With the filter the nominal poles are
# -25.8 +- 14.0j and -74.2 +- 153.2j (not all at -50).
# Measured (RMS tracking error, ideal / encoder sensor): paper_sim1 0.055 / 0.67 mrad,
# paper_sim1_disturbed 0.43 / 0.79 mrad; saturated 0.1 % of the steps (the start).
defaults:
  - pid_schema
  - _self_
