# Yaw disturbances of the rig [N m]: reaction torque, 1 - cos gusts, Gauss-Markov turbulence.
# Why these sizes: docs/presets.md#disturbanceheli_gusts
kind: gust
offset: 1.5
amplitude: 1.0
gust_duration: 1.0
gust_period: 7.0
t_start: 6.0
turbulence_std: 0.15
turbulence_tau: 0.3
