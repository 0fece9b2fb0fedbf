# Tune a controller's settings with a fixed budget (rhonn_mj/runners/tune.py):
#   python experiments/tune.py -m tune=heli_adrc hydra.sweeper.n_trials=8
# The run config plus `tune` (plants, seeds, objective); the preset conf/tune/<name>.yaml
# chooses experiment, controller, plants and the search space. Usage: docs/howto/tuning.md
defaults:
  - tune_schema          # the typed `tune` node (rhonn_mj.runners.tune.TuneSettings)
  - config               # everything of a run (conf/config.yaml)
  - _self_
  - tune: heli_adrc      # conf/tune/<preset>.yaml
  - override hydra/sweeper: optuna     # pip install hydra-optuna-sweeper (extra `cluster`)

tune:
  seeds: [0]
  objective: mean        # mean | max of the runs' RMS tracking error after metrics.t_start
  penalty: 1000.0        # a run that diverged, failed or could not be built (> divergence_bound)

hydra:
  callbacks:
    run_guard:           # RunGuard + the search space, plants and tune settings checked first
      _target_: rhonn_mj.runners.tune.TuneGuard
  run:
    dir: outputs/tune/${hydra.runtime.choices.tune}/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweep:
    dir: multirun/tune/${hydra.runtime.choices.tune}/${now:%Y-%m-%d_%H-%M-%S-%f}
    subdir: ${hydra.job.num}
  sweeper:
    direction: minimize
    n_trials: 20         # the budget: trials (each runs every plant x seed)
    n_jobs: 1            # trials per batch handed to the launcher (its parallelism)
    sampler:
      seed: 0            # TPE: the same trials for the same budget and results
