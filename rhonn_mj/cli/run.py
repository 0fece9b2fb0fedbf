"""Run one experiment (or a sweep with -m): ``rhonn-run experiment=NAME``.

Writes metrics.json, trajectory.npz and run.rrd into Hydra's run directory; all the
work is in :func:`rhonn_mj.runners.experiment.run`. Exit status
(:data:`rhonn_mj.runners.exit_status.EXIT_CODES`): 0 ok, 1 diverged, 2 a bad setting
(a short message, no traceback; ``HYDRA_FULL_ERROR=1`` shows it), 3 an error during the
run, 130 interrupted (Ctrl-C or SIGTERM). A run that ended ok but tracked poorly
(``tracking: poor`` in metrics.json, flagged in the printout) exits 0. In a sweep every
job runs; the sweep then exits with the worst job's status and lists the jobs that did
not end ok, and those that tracked poorly. A user's own
config directory: ``--config-dir DIR`` or ``hydra.searchpath=[file://DIR]``
(:mod:`rhonn_mj.cli.common`).
"""

from __future__ import annotations

import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from rhonn_mj.cli.common import launch
from rhonn_mj.config import register_configs
from rhonn_mj.resources import conf_dir
from rhonn_mj.runners.exit_status import (
    SettingError,
    exit_code,
    hydra_exit_status,
    job_in_worker,
    report_setting_error,
    show_traceback,
    what_was_written,
)

__all__ = ["main"]

register_configs()


@hydra_exit_status  # Hydra's own errors (a key that does not exist, ...): exit 2
@hydra.main(version_base=None, config_path=str(conf_dir()), config_name="config")
def app(cfg: DictConfig) -> dict:
    from rhonn_mj.runners.experiment import run  # here: Hydra's --help needs none of it

    hydra_cfg = HydraConfig.get()
    sweep = hydra_cfg.mode == RunMode.MULTIRUN
    metrics = {"status": "error"}
    try:
        metrics = run(cfg, out_dir=hydra_cfg.runtime.output_dir)
    except SettingError as exc:
        if show_traceback():
            raise
        report_setting_error(exc)
        metrics = {"status": "setting"}
    except KeyboardInterrupt:
        if sweep and job_in_worker():  # a parallel sweep's job: its process stops the sweep
            return {"status": "interrupted", "rms_tracking_error": None}
        if sweep:
            raise  # Ctrl-C stops the sweep; this job's files say "interrupted"
        print(f"interrupted: {what_was_written(hydra_cfg.runtime.output_dir)}", file=sys.stderr)
        sys.exit(exit_code("interrupted"))
    except Exception as exc:  # the run wrote what it had, with status "error"
        if show_traceback():
            raise
        print(
            f"error during the run: {exc!r}; {what_was_written(hydra_cfg.runtime.output_dir)}",
            file=sys.stderr,
        )
        metrics = {"status": "error"}
    if not sweep and metrics["status"] != "ok":
        sys.exit(exit_code(metrics["status"]))
    return {
        "status": metrics["status"],
        "tracking": metrics.get("tracking"),
        "rms_tracking_error": metrics.get("rms_tracking_error"),
    }


def main() -> None:
    """``rhonn-run``: the arguments are Hydra's (``sys.argv``)."""
    launch(app)


if __name__ == "__main__":
    main()
