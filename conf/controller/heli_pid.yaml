# PID baseline on the helicopter yaw rig. ONE setting for heli_yaw_light / heli_yaw /
# heli_yaw_heavy (never retuned per variant):
#   python experiments/run.py -m experiment=heli_course controller=heli_pid \
#       plant=heli_yaw_light,heli_yaw,heli_yaw_heavy sensor=ideal,encoder recording=off
# Design (rhonn_mj/control/pid.py):
# - A PID cannot place the four poles of b0/s^3 (rho = 3, lag kept), so it is designed on
#   the rho = 2 reading, the lag ignored: b0 = 5 rad s^-2 N^-1, the heli_rho2 preset's
#   g_init (light 7.5, nominal 3.75, heavy 1.875). Feedforward y_d''/b0. The plant keeps
#   plant.relative_degree 3 (the reference carries y_d''' too; the PID does not use it).
# - Bandwidth: the RHONN rho = 2 preset's control poles (-1) are too slow to be the rule
#   (they rely on its fast f_hat). Rule: the highest omega in {1, 2, 3, 5} with omega <=
#   1 / (2 tau) of the NOMINAL rig's tail lag (tau = 0.15 s: 3.3 rad/s), i.e. the loop
#   kept a factor 2 below the unmodelled lag pole. omega = 3: kp = 5.4, ki = 5.4, kd = 1.8.
#   Measured on heli_course (RMS tracking error [rad], ideal sensor), nominal rig only:
#   omega = 1: 0.576, 2: 0.132, 3: 0.077, 5: 0.037 -- all stable there, so "highest stable
#   on the nominal rig" alone would pick 5; but the nominal rig's linearized loop (lag
#   included) is then damped at zeta = 0.10 (0.34 at omega = 3), and unchanged on
#   heli_yaw_heavy it is unstable (limit cycle against the thrust limits: 0.80 rad RMS,
#   52 % saturated; light 0.024, nominal 0.037). omega = 3: light 0.059, nominal 0.077,
#   heavy 0.139, never saturated.
# - Derivative filter N = 250 rad/s, the heli_rho2 RHONN observer's bandwidth (the arm's
#   rule); the encoder's quantization costs < 1 % RMS with it.
# - Anti-windup: back-calculation at the rule kt = sqrt(ki/kd) = omega/sqrt(3) = 1.7 1/s.
defaults:
  - pid_schema
  - _self_
bandwidth: 3.0            # omega [rad/s]: poles of b0/s^2 at -3, (s + 3)^3
b0: 5.0                   # rho = 2 reading: L/J between light 7.5 and heavy 1.875
derivative_filter: 250.0  # N [rad/s]
