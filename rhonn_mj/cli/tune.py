"""Tune a controller with a fixed budget: ``rhonn-tune -m tune=heli_adrc``.

Composes ``conf/tune.yaml`` (the run config plus ``tune``; Hydra's Optuna sweeper) with
the preset ``conf/tune/<name>.yaml`` (or the user's config dir's); with ``-m`` Optuna
runs ``hydra.sweeper.n_trials`` trials, each a job that runs every plant and seed of the
preset at the trial's settings and returns the objective (:mod:`rhonn_mj.runners.tune`);
the best setting goes to ``<sweep dir>/optimization_results.yaml``, each trial's runs to
``<job dir>/trial.json``. Without ``-m``: one trial at the preset's own values.
A tuning none of whose runs ended ok (every objective the penalty: each run diverged
or could not be built) says so and exits with the worst run's status (1 diverged, 2 a
setting, 3 an error), not 0. Launchers as for ``rhonn-run``
(``hydra/launcher=joblib hydra.sweeper.n_jobs=2``). Bad input (a search-space key that
is not a setting, a missing plugin) is one line and exit status 2 before any simulation.
"""

from __future__ import annotations

import logging
import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from rhonn_mj.cli.common import compose_app, launch
from rhonn_mj.resources import conf_dir
from rhonn_mj.runners.exit_status import (
    SettingError,
    exit_code,
    hydra_exit_status,
    report_setting_error,
    show_traceback,
)
from rhonn_mj.runners.tune import penalty_only, register_tune_configs, run_trial, search_space

__all__ = ["main"]

register_tune_configs()


@hydra_exit_status  # Hydra's own errors (a key that does not exist, ...): exit 2
@hydra.main(version_base=None, config_path=str(conf_dir()), config_name="tune")
def app(cfg: DictConfig) -> float:
    hydra_cfg = HydraConfig.get()
    keys = list(search_space(hydra_cfg))
    try:
        value, summary = run_trial(
            cfg,
            lambda overrides: compose_app(hydra_cfg.job.config_name, overrides),
            overrides=list(hydra_cfg.overrides.task),
            out_dir=hydra_cfg.runtime.output_dir,
            space_keys=keys,
        )
    except SettingError as exc:  # checked before the sweep (TuneGuard); a single run's
        if show_traceback() or hydra_cfg.mode == RunMode.MULTIRUN:
            raise
        report_setting_error(exc)
        sys.exit(exit_code("setting"))
    if hydra_cfg.mode != RunMode.MULTIRUN:  # a sweep says so once it is over (TuneGuard)
        found = penalty_only([summary])
        if found is not None:
            print(f"error: the trial scored the penalty: {found[0]}", file=sys.stderr)
            sys.exit(found[1])
    return value


def main() -> None:
    """``rhonn-tune``: the arguments are Hydra's (``sys.argv``)."""
    logging.getLogger("alembic").setLevel(logging.WARNING)  # Optuna's storage: 7 lines
    # before Hydra, whose messages for a missing plugin or preset exit 1 (not 2) and do
    # not name the package
    launch(app, plugins=[("hydra/sweeper", "optuna")], presets="tune")


if __name__ == "__main__":
    main()
