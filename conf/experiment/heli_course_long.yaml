# @package _global_
# heli_course repeated for 300 s, to check that the adaptive weights do not drift:
# the 35 s course (0 -> 60 deg -> -30 deg -> 0, steps at 4, 14 and 25 s) followed by an
# 18 s hold, every 53 s, six times. The period is 53 s so that t = 35 s and t = 300 s
# (= 35 + 5 x 53) fall at the same point of the course (7 s into the hold after the
# last step) and, with the gusts every 7 s from 6 s, both between two gusts.
#   python experiments/run.py experiment=heli_course_long controller=heli_rhonn \
#       plant=heli_yaw sensor=encoder recording=off
# Everything else (plant, disturbance, metrics window) is heli_course's.
name: heli_course_long
defaults:
  - heli_course
reference:
  kind: steps
  initial: 0.0
  steps:                                  # heights in rad: +60 deg, -90 deg, +30 deg
    - {t_start: 4.0, duration: 3.0, height: 1.0471975511965976}
    - {t_start: 14.0, duration: 4.0, height: -1.5707963267948966}
    - {t_start: 25.0, duration: 3.0, height: 0.5235987755982988}
    - {t_start: 57.0, duration: 3.0, height: 1.0471975511965976}
    - {t_start: 67.0, duration: 4.0, height: -1.5707963267948966}
    - {t_start: 78.0, duration: 3.0, height: 0.5235987755982988}
    - {t_start: 110.0, duration: 3.0, height: 1.0471975511965976}
    - {t_start: 120.0, duration: 4.0, height: -1.5707963267948966}
    - {t_start: 131.0, duration: 3.0, height: 0.5235987755982988}
    - {t_start: 163.0, duration: 3.0, height: 1.0471975511965976}
    - {t_start: 173.0, duration: 4.0, height: -1.5707963267948966}
    - {t_start: 184.0, duration: 3.0, height: 0.5235987755982988}
    - {t_start: 216.0, duration: 3.0, height: 1.0471975511965976}
    - {t_start: 226.0, duration: 4.0, height: -1.5707963267948966}
    - {t_start: 237.0, duration: 3.0, height: 0.5235987755982988}
    - {t_start: 269.0, duration: 3.0, height: 1.0471975511965976}
    - {t_start: 279.0, duration: 4.0, height: -1.5707963267948966}
    - {t_start: 290.0, duration: 3.0, height: 0.5235987755982988}
sim:
  duration: 300.0
