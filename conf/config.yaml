# One run of rhonn_mj. `python experiments/run.py` runs the default experiment
# (paper_sim2); choose another with `experiment=NAME`, override any setting with
# `group.key=value`, sweep with `-m`.
defaults:
  - rhonn_mj_schema
  - plant: single_link_arm
  - sensor: ideal
  - controller: rhonn
  - reference: sine
  - disturbance: none
  - recording: file
  - _self_
  - experiment: paper_sim2

sim:
  duration: 20.0
  control_period: 0.001

metrics:
  t_start: 5.0

seed: 0
overwrite: false        # true: replace a run already in the output directory

hydra:
  callbacks:
    run_guard:          # refuse occupied output dirs; a sweep's exit status (README)
      _target_: rhonn_mj.runners.exit_status.RunGuard
  run:
    dir: outputs/${name}/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweep:
    dir: multirun/${now:%Y-%m-%d_%H-%M-%S-%f}
    subdir: ${hydra.job.num}
  job:
    chdir: false
