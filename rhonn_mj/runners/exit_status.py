"""Exit statuses of the entry points, and the Hydra callback that sets them for sweeps.

A run's outcome is one of :data:`EXIT_CODES`. A single run exits with its code. In a
multirun every job runs whatever the others did (a failing job never stops the sweep);
:class:`RunGuard` collects the outcomes and, once the sweep is over, prints the jobs that
did not end ``ok`` and exits with the worst code. It also refuses, before Hydra writes
anything into it, an output directory that already holds a run, unless
``overwrite=true`` (then the old run's files are removed first).

Hydra calls ``on_job_end`` where the job runs: in the sweep's own process with the basic
launcher, but in a worker process with the joblib and submitit launchers, on a copy of
the callback. So each job's outcome is also written to ``<job dir>/.hydra/job_status.json``
(:data:`JOB_STATUS_FILE`, tagged with the sweep's id), and ``on_multirun_end``, in the
sweep's process, reads those of its own sweep. A job that returns no status (a tuning
trial's objective) counts as ``ok`` if it returned at all.

Errors from bad settings are a short message (the setting, what was wrong, what is
expected) on stderr without a traceback; ``HYDRA_FULL_ERROR=1`` shows the traceback.
"""

from __future__ import annotations

import json
import os
import sys
import uuid
from pathlib import Path
from typing import Any

from hydra.core.utils import JobStatus
from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from rhonn_mj.files import clear_run, existing_run, write_text

__all__ = [
    "EXIT_CODES",
    "JOB_STATUS_FILE",
    "RunGuard",
    "SettingError",
    "exit_code",
    "report_setting_error",
]

#: status -> exit code. ``setting`` is a bad setting, found before the first step.
EXIT_CODES = {"ok": 0, "diverged": 1, "setting": 2, "error": 3, "interrupted": 130}

#: Where a sweep job's outcome is written, relative to the job's output directory.
JOB_STATUS_FILE = Path(".hydra") / "job_status.json"


class SettingError(ValueError):
    """A bad setting, found before any simulation step; its message names the setting."""


def exit_code(status: str) -> int:
    return EXIT_CODES.get(status, EXIT_CODES["error"])


def show_traceback() -> bool:
    return os.environ.get("HYDRA_FULL_ERROR", "") == "1"


def report_setting_error(exc: BaseException, where: str = "") -> None:
    """Print ``error: <message>`` (and where) to stderr, without a traceback."""
    prefix = f"{where}: " if where else ""
    print(f"error: {prefix}{exc}", file=sys.stderr)
    print("(set HYDRA_FULL_ERROR=1 for the traceback)", file=sys.stderr)


def _refuse_or_clear(directory: Path, overwrite: bool) -> None:
    found = existing_run(directory)
    if not found:
        return
    if not overwrite:
        report_setting_error(
            SettingError(
                f"the output directory {str(directory)!r} already holds a run "
                f"({', '.join(found)}); "
                "choose another hydra.run.dir / hydra.sweep.dir, or pass overwrite=true to "
                "replace it"
            )
        )
        sys.exit(EXIT_CODES["setting"])
    clear_run(directory, log=lambda m: print(m, file=sys.stderr))


def _job_status(job_return: Any) -> str:
    """A job's status: its returned dict's ``status``; ``ok`` for any other value it
    returned (a tuning objective); ``error`` if the task raised."""
    value = getattr(job_return, "_return_value", None)
    if isinstance(value, dict):
        return str(value.get("status", "error"))
    if getattr(job_return, "status", None) == JobStatus.COMPLETED:
        return "ok"
    return "error"


class RunGuard(Callback):
    """Refuse occupied output directories; exit a sweep with the worst job's code."""

    def __init__(self) -> None:
        # job output dir -> (job number, overrides, status), for the jobs run in this process
        self.jobs: dict[str, tuple[int, list[str], str]] = {}
        self.sweep_id = ""  # set before the jobs start; a worker's copy carries it

    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        _refuse_or_clear(Path(config.hydra.run.dir), bool(config.get("overwrite", False)))

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        sweep = Path(config.hydra.sweep.dir)
        if sweep.is_dir():
            for sub in [sweep, *sorted(p for p in sweep.iterdir() if p.is_dir())]:
                _refuse_or_clear(sub, bool(config.get("overwrite", False)))
        self.sweep_id = uuid.uuid4().hex

    def on_job_end(self, config: DictConfig, job_return: Any, **kwargs: Any) -> None:
        if config.hydra.mode is None or str(config.hydra.mode) != "RunMode.MULTIRUN":
            return
        out = os.path.abspath(str(config.hydra.runtime.output_dir))
        record = dict(
            sweep=self.sweep_id,
            num=int(config.hydra.job.num),
            overrides=list(job_return.overrides or []),
            status=_job_status(job_return),
        )
        self.jobs[out] = (record["num"], record["overrides"], record["status"])
        try:  # for the sweep's process, when this job runs in a worker (joblib, submitit)
            path = Path(out) / JOB_STATUS_FILE
            path.parent.mkdir(parents=True, exist_ok=True)
            write_text(path, json.dumps(record) + "\n")
        except OSError as exc:
            print(f"warning: could not write {JOB_STATUS_FILE}: {exc!r}", file=sys.stderr)

    def _sweep_jobs(self, sweep: Path) -> dict[str, tuple[int, list[str], str]]:
        """This sweep's jobs: those run here, and those whose worker wrote a status."""
        jobs = dict(self.jobs)
        if sweep.is_dir():
            for path in sweep.rglob(JOB_STATUS_FILE.name):
                out = os.path.abspath(path.parent.parent)
                if path.parent.name != JOB_STATUS_FILE.parent.name or out in jobs:
                    continue
                try:
                    record = json.loads(path.read_text())
                except (OSError, ValueError):
                    continue
                if record.get("sweep") == self.sweep_id:
                    jobs[out] = (record["num"], record["overrides"], record["status"])
        return jobs

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        jobs = self._sweep_jobs(Path(config.hydra.sweep.dir))
        failed = sorted(job for job in jobs.values() if job[2] != "ok")
        if not failed:
            return
        print(f"{len(failed)} job(s) did not end ok:", file=sys.stderr)
        for num, overrides, status in failed:
            print(f"  #{num} {status}: {' '.join(overrides)}", file=sys.stderr)
        sys.exit(max(exit_code(status) for _, _, status in failed))
