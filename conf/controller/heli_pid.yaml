# PID on the yaw rig, one setting for three rigs, designed on the rho = 2 reading.
# Why: docs/controllers/baselines.md#heli_pid; results: docs/results/comparison.md
defaults:
  - pid_schema
  - _self_
bandwidth: 3.0            # omega [rad/s]: poles of b0/s^2 at -3, (s + 3)^3
b0: 5.0                   # rho = 2 reading: L/J between light 7.5 and heavy 1.875
derivative_filter: 250.0  # N [rad/s]
