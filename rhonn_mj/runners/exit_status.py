"""Exit statuses of the entry points, and the Hydra callback that sets them for sweeps.

A run's outcome is one of :data:`EXIT_CODES`. A single run exits with its code. In a
multirun every job runs whatever the others did (a failing job never stops the sweep);
:class:`RunGuard` collects the outcomes and, once the sweep is over, prints the jobs that
did not end ``ok`` and exits with the worst code. It also refuses, before Hydra writes
anything into it, an output directory that already holds a run, unless
``overwrite=true`` (then the old run's files are removed first).

Errors from bad settings are a short message (the setting, what was wrong, what is
expected) on stderr without a traceback; ``HYDRA_FULL_ERROR=1`` shows the traceback.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from rhonn_mj.files import clear_run, existing_run

__all__ = ["EXIT_CODES", "RunGuard", "SettingError", "exit_code", "report_setting_error"]

#: status -> exit code. ``setting`` is a bad setting, found before the first step.
EXIT_CODES = {"ok": 0, "diverged": 1, "setting": 2, "error": 3, "interrupted": 130}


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
                f"the output directory {str(directory)!r} already holds a run ({', '.join(found)}); "
                "choose another hydra.run.dir / hydra.sweep.dir, or pass overwrite=true to "
                "replace it"
            )
        )
        sys.exit(EXIT_CODES["setting"])
    clear_run(directory, log=lambda m: print(m, file=sys.stderr))


class RunGuard(Callback):
    """Refuse occupied output directories; exit a sweep with the worst job's code."""

    def __init__(self) -> None:
        self.failed: list[tuple[list[str], str]] = []

    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        _refuse_or_clear(Path(config.hydra.run.dir), bool(config.get("overwrite", False)))

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        sweep = Path(config.hydra.sweep.dir)
        if sweep.is_dir():
            for sub in [sweep, *sorted(p for p in sweep.iterdir() if p.is_dir())]:
                _refuse_or_clear(sub, bool(config.get("overwrite", False)))

    def on_job_end(self, config: DictConfig, job_return: Any, **kwargs: Any) -> None:
        if config.hydra.mode is None or str(config.hydra.mode) != "RunMode.MULTIRUN":
            return
        status = "error"
        value = getattr(job_return, "_return_value", None)
        if isinstance(value, dict):
            status = value.get("status", "error")
        if status != "ok":
            self.failed.append((list(job_return.overrides), status))

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        if not self.failed:
            return
        print(f"{len(self.failed)} job(s) did not end ok:", file=sys.stderr)
        for overrides, status in self.failed:
            print(f"  {status}: {' '.join(overrides)}", file=sys.stderr)
        sys.exit(max(exit_code(status) for _, status in self.failed))
