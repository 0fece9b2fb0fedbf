"""Run one experiment (or a sweep with -m): ``python experiments/run.py experiment=NAME``.

Writes metrics.json, trajectory.npz and run.rrd into Hydra's run directory; all the
work is in :func:`rhonn_mj.runners.experiment.run`. Exit status
(:data:`rhonn_mj.runners.exit_status.EXIT_CODES`): 0 ok, 1 diverged, 2 a bad setting
(a short message, no traceback; ``HYDRA_FULL_ERROR=1`` shows it), 3 an error during the
run, 130 interrupted (Ctrl-C or SIGTERM). In a sweep every job runs; the sweep then
exits with the worst job's status and lists the jobs that did not end ok.
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from rhonn_mj.config import register_configs
from rhonn_mj.runners.exit_status import (
    SettingError,
    exit_code,
    hydra_exit_status,
    interrupted_line,
    job_in_worker,
    report_setting_error,
    show_traceback,
    what_was_written,
)
from rhonn_mj.runners.experiment import run
from rhonn_mj.runners.tune import require_plugins

register_configs()


@hydra_exit_status  # Hydra's own errors (a key that does not exist, ...): exit 2
@hydra.main(
    version_base=None,
    config_path=str(Path(__file__).resolve().parents[1] / "conf"),
    config_name="config",
)
def main(cfg: DictConfig) -> dict:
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
    return {"status": metrics["status"], "rms_tracking_error": metrics.get("rms_tracking_error")}


if __name__ == "__main__":
    require_plugins(sys.argv[1:])  # hydra/launcher=joblib etc. not installed: name the package
    try:
        main()
    except KeyboardInterrupt as exc:  # a sweep stopped by a signal (a single run exits above)
        if show_traceback():
            raise
        print(interrupted_line(exc), file=sys.stderr)
        sys.exit(exit_code("interrupted"))
