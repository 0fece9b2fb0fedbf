# @package _global_
# Helicopter yaw rig: heading steps 0 -> 60 deg -> -30 deg -> 0 under disturbance/heli_gusts;
# errors from t = 3 s, after the start transient, before the first step.
# Why: docs/presets.md#experimentheli_course; results: docs/results/rig.md
name: heli_course
defaults:
  - override /plant: heli_yaw
  - override /controller: heli_rho3
  - override /reference: steps
  - override /disturbance: heli_gusts
reference:
  kind: steps
  initial: 0.0
  steps:                                  # heights in rad: +60 deg, -90 deg, +30 deg
    - {t_start: 4.0, duration: 3.0, height: 1.0471975511965976}
    - {t_start: 14.0, duration: 4.0, height: -1.5707963267948966}
    - {t_start: 25.0, duration: 3.0, height: 0.5235987755982988}
sim:
  duration: 35.0
metrics:
  t_start: 3.0
