# Written by experiments/equal_budget.py: every controller tuned with the same
# budget (30 Optuna trials, sensor encoder; objective: mean
# RMS tracking error [rad] over the family's plants). Use with
#   python experiments/compare.py tuned=<this file>
n_trials: 30
sensor: encoder
families:
  arm:
  - kind: rhonn
    preset: rhonn
    tune: arm_rhonn
    experiment: paper_sim1_disturbed
    objective: 0.0010439582050060247
    overrides:
    - controller.controller_bandwidth=147.80571702858123
    - controller.observer_bandwidth=225.83104346840176
    - controller.gamma1=535906.3446909025
  - kind: pid
    preset: pid
    tune: arm_pid
    experiment: paper_sim1_disturbed
    objective: 0.0007184869870192415
    overrides:
    - controller.bandwidth=88.21746141584718
    - controller.derivative_filter=326.95593723205354
  - kind: adrc
    preset: adrc
    tune: arm_adrc
    experiment: paper_sim1_disturbed
    objective: 0.0007203412685936714
    overrides:
    - controller.controller_bandwidth=86.83389054982547
    - controller.observer_bandwidth=363.198303922065
  - kind: hgo_fl
    preset: hgo_fl
    tune: arm_hgo_fl
    experiment: paper_sim1_disturbed
    objective: 0.001070376592683276
    overrides:
    - controller.controller_bandwidth=147.42164087553127
    - controller.observer_bandwidth=599.2019745063346
  rig:
  - kind: rhonn
    preset: heli_rho3
    tune: heli_rho3
    experiment: heli_course
    objective: 0.002831610492039446
    overrides:
    - controller.controller_bandwidth=7.051571917624367
    - controller.observer_bandwidth=163.80652965066923
    - controller.gamma1=284148875.2612017
  - kind: pid
    preset: heli_pid
    tune: heli_pid
    experiment: heli_course
    objective: 0.08770138390984161
    overrides:
    - controller.bandwidth=3.4140471552034217
    - controller.derivative_filter=57.685847199969274
  - kind: adrc
    preset: heli_adrc
    tune: heli_adrc
    experiment: heli_course
    objective: 0.00356277575973033
    overrides:
    - controller.controller_bandwidth=9.318878455147457
    - controller.observer_bandwidth=126.34041288847452
  - kind: hgo_fl
    preset: heli_hgo_fl
    tune: heli_hgo_fl
    experiment: heli_course
    objective: 0.02446227135282764
    overrides:
    - controller.controller_bandwidth=18.464435762729295
    - controller.observer_bandwidth=232.53135229025347
