# @package _global_
# Helicopter yaw rig: sinusoidal heading (30 deg, 0.2 Hz) under disturbance/heli_gusts.
# Usage: docs/presets.md#experimentheli_sine
name: heli_sine
defaults:
  - override /plant: heli_yaw
  - override /controller: heli_rho3
  - override /reference: sine
  - override /disturbance: heli_gusts
reference:
  kind: sine
  amplitude: 0.5235987755982988           # 30 deg
  frequency: 0.2                          # Hz
  phase: 0.0
  offset: 0.0
sim:
  duration: 30.0
metrics:
  t_start: 3.0
