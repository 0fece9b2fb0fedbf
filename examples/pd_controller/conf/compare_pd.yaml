# A comparison grid of one's own: the example PD (both classes) beside two of the
# suite's controllers, on the arm. Run it with
#   python experiments/compare.py --config-dir examples/pd_controller/conf \
#       --config-name compare_pd hydra.run.dir=DIR
# (add 'overrides=["sim.duration=2","metrics.t_start=1"]' for a quick look).
defaults:
  - compare_schema
  - _self_

sensors: [ideal, encoder]

families:
  arm:
    unit: mrad
    plants: [single_link_arm]
    cases:
      - {name: paper_sim1, experiment: paper_sim1}
      - {name: paper_sim1_disturbed, experiment: paper_sim1_disturbed}
      # every controller's prior of g 15x too large (nominal_gain: the PD's b0)
      - {name: poor_g_estimate, experiment: paper_sim1_disturbed, nominal_g: 30.0}
    controllers:
      - {kind: pd, preset: pd}
      - {kind: pd_numba, preset: pd_numba}
      - {kind: pid, preset: pid}
      - {kind: rhonn, preset: rhonn}

hydra:
  run:
    dir: outputs/compare_pd/${now:%Y-%m-%d_%H-%M-%S-%f}
  job:
    chdir: false
