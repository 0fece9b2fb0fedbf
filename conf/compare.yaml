# The comparison grid of experiments/compare.py: every controller on the same loop,
# plants and sensors, one setting per controller kind and plant family (never retuned
# per plant). The oracle (computed_torque) is a reference, not a bound.
#   python experiments/compare.py hydra.run.dir=DIR
#   python experiments/compare.py hydra.run.dir=DIR 'overrides=["sim.duration=2","metrics.t_start=1"]'
#   python experiments/compare.py hydra.run.dir=DIR resume=true     # finish a stopped one
# Each row is written when it finishes (DIR/comparison.rows.jsonl, DIR/comparison.csv);
# Ctrl-C or SIGTERM keeps them, and resume=true runs only the cells still missing.
defaults:
  - compare_schema
  - _self_

sensors: [ideal, encoder, cheap]

families:
  arm:
    unit: mrad
    plants: [single_link_arm]
    cases:
      - {name: paper_sim1, experiment: paper_sim1}
      - {name: paper_sim1_disturbed, experiment: paper_sim1_disturbed}
      # every controller's prior of g 15x too large (the arm's g is 2)
      - {name: poor_g_estimate, experiment: paper_sim1_disturbed, nominal_g: 30.0}
    controllers:
      - {kind: rhonn, preset: rhonn}
      - {kind: rhonn, preset: rhonn_supervised}
      - {kind: rhonn, preset: rhonn_fast}
      - {kind: pid, preset: pid}
      - {kind: adrc, preset: adrc}
      - {kind: hgo_fl, preset: hgo_fl}
      - {kind: computed_torque, preset: computed_torque}
  rig:
    unit: deg
    plants: [heli_yaw_light, heli_yaw, heli_yaw_heavy]
    cases:
      - {name: heli_course, experiment: heli_course}
    controllers:
      - {kind: rhonn, preset: heli_rho3}
      - {kind: rhonn, preset: heli_rho3_noisy}
      - {kind: rhonn, preset: heli_rho2, overrides: [plant.relative_degree=2]}
      - {kind: rhonn, preset: heli_rhonn}
      - {kind: rhonn, preset: heli_rhonn_noisy}
      - {kind: pid, preset: heli_pid}
      - {kind: adrc, preset: heli_adrc}
      - {kind: adrc, preset: heli_adrc_noisy}
      - {kind: hgo_fl, preset: heli_hgo_fl}
      - {kind: computed_torque, preset: heli_computed_torque}

# The equal-budget rows (experiments/equal_budget.py, then compare.py tuned=DIR/tuned.yaml):
# every tune preset below gets the same Optuna trials, sensor and objective. On the
# command line `budget.tune={arm:[arm_pid]}` merges into this mapping (the rig's presets
# stay); `budget.tune={arm:[arm_pid],rig:[]}` runs the arm's PID alone.
budget:
  n_trials: 30
  sensor: encoder
  tune:
    arm: [arm_rhonn, arm_pid, arm_adrc, arm_hgo_fl]
    rig: [heli_rho3, heli_pid, heli_adrc, heli_hgo_fl]
tuned: null          # a tuned.yaml of experiments/equal_budget.py: its settings join the grid
resume: false        # true: run only the cells DIR's rows file of this grid lacks

hydra:
  callbacks:
    compare_guard:       # an occupied output dir is refused before Hydra writes into it
      _target_: rhonn_mj.runners.compare.CompareGuard
  run:
    dir: outputs/compare/${now:%Y-%m-%d_%H-%M-%S-%f}
  job:
    chdir: false
