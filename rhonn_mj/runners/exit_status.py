"""Exit statuses of the entry points, and the Hydra callback that sets them for sweeps.

A run's outcome is one of :data:`EXIT_CODES`. A single run exits with its code. In a
multirun every job runs whatever the others did (a failing job never stops the sweep);
:class:`RunGuard` collects the outcomes and, once the sweep is over, prints the jobs that
did not end ``ok`` and exits with the worst code. It also refuses, before Hydra writes
anything into it, an output directory that already holds a run, unless
``overwrite=true`` (then the old run's files are removed first), and one that another live
process is writing into, whatever ``overwrite`` says: it claims the run's directory (a
sweep's directory, each job's directory) for as long as it writes there
(:func:`rhonn_mj.files.claim_directory`). For a sweep whose jobs run in local worker
processes (joblib, submitit_local) it installs :mod:`rhonn_mj.runners.sweep_stop` in the
sweep's process: a stop signal or a job process's death then ends the sweep with every
job's files kept or marked, and one line per job that did not end ``ok``.

Hydra calls ``on_job_end`` where the job runs: in the sweep's own process with the basic
launcher, but in a worker process with the joblib and submitit launchers, on a copy of
the callback. So each job's outcome is also written to ``<job dir>/.hydra/job_status.json``
(:data:`JOB_STATUS_FILE`, tagged with the sweep's id), and ``on_multirun_end``, in the
sweep's process, reads those of its own sweep. A job that returns no status (a tuning
trial's objective) counts as ``ok`` if it returned at all. A job that ended ok but
returned ``tracking: poor`` (:mod:`rhonn_mj.sim.metrics`) is listed too, after the
sweep, without changing its exit status.

Errors from bad settings are a short message (the setting, what was wrong, what is
expected) on stderr without a traceback; ``HYDRA_FULL_ERROR=1`` shows the traceback.

Errors Hydra itself finds while composing the config (an override of a key that does not
exist, an unknown config group option, a malformed override, a value of the wrong type)
are bad settings too: :func:`hydra_exit_status` wraps each entry point's ``hydra.main``
so that they exit 2, not Hydra's 1 (which here would read "diverged").
"""

from __future__ import annotations

import functools
import json
import os
import sys
import traceback
import uuid
from collections.abc import Callable
from pathlib import Path
from typing import Any

from hydra.core.utils import JobStatus
from hydra.errors import ConfigCompositionException, MissingConfigException, OverrideParseException
from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from rhonn_mj.files import (
    TOOL_FILES,
    DirectoryInUse,
    claim_directory,
    clear_run,
    existing_run,
    release_directory,
    tool_outputs,
    write_text,
)
from rhonn_mj.runners import sweep_stop

__all__ = [
    "EXIT_CODES",
    "JOB_STATUS_FILE",
    "RunGuard",
    "SettingError",
    "exit_code",
    "guarded",
    "hydra_exit_status",
    "interrupted_line",
    "job_in_worker",
    "report_setting_error",
    "what_was_written",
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


#: Hydra's exceptions for a config it could not compose from the command line: a key that
#: does not exist, a type mismatch against the schema, ``+`` / ``~`` of a wrong key
#: (ConfigCompositionException), an unknown group option (MissingConfigException, a
#: subclass), an override that does not parse (OverrideParseException). All public
#: (``hydra.errors``), all bad settings.
COMPOSITION_ERRORS = (ConfigCompositionException, OverrideParseException)


def _status_of(exc: BaseException) -> str:
    """``setting`` for a composition error or a SettingError, ``error`` for anything else."""
    return "setting" if isinstance(exc, (*COMPOSITION_ERRORS, SettingError)) else "error"


def _setting_named(exc: BaseException) -> str:
    """``'<setting>'`` a Hydra composition error is about, as its exception tells it, or
    the first line of its message."""
    if isinstance(exc, OverrideParseException) and getattr(exc, "override", None):
        return repr(str(exc.override))  # its message alone does not name the override
    if isinstance(exc, MissingConfigException) and getattr(exc, "missing_cfg_file", None):
        group, _, option = str(exc.missing_cfg_file).rpartition("/")
        return repr(f"{group}={option}" if group else option)
    full_key = getattr(exc.__cause__, "full_key", None)  # omegaconf's error: the key
    if full_key:
        return repr(str(full_key))
    lines = str(exc).strip().splitlines()
    return lines[0] if lines else type(exc).__name__


def _by_hydra(stop: SystemExit) -> bool:
    """Whether ``stop`` was raised by Hydra's own code (the innermost frame of its
    traceback is in a ``hydra.`` module), not by the task or a callback of ours."""
    tb = stop.__traceback__
    while tb is not None and tb.tb_next is not None:
        tb = tb.tb_next
    return tb is not None and str(tb.tb_frame.f_globals.get("__name__", "")).startswith("hydra.")


def hydra_exit_status(main: Callable[..., Any]) -> Callable[..., Any]:
    """Wrap a ``@hydra.main`` function so that what Hydra's error handler reports exits
    with one of :data:`EXIT_CODES`, not 1: 2 for a config Hydra could not compose
    (:data:`COMPOSITION_ERRORS`, before or during a sweep) or a :class:`SettingError`
    that reached Hydra, 3 for any other exception. Use it above ``@hydra.main``.

    Hydra runs every step of ``hydra.main`` (composing the config, the run or the sweep,
    the task) under ``hydra._internal.utils.run_and_report``, which prints the exception
    (only the message for Hydra's own "compact" errors, which name the setting; otherwise
    a trimmed traceback) and calls ``sys.exit(1)`` *inside its* ``except`` *block*. So the
    ``SystemExit(1)`` it raises carries the reported exception as ``__context__``
    (Python's implicit exception chaining): this wrapper takes an exit 1 raised from a
    ``hydra.`` module's frame with an exception as context as Hydra's report, prints one
    more line naming the setting, and exits with the right status. Nothing of Hydra is
    patched, and no private name is imported or matched: it relies only on the handler
    exiting from within its ``except`` block, which holds for the hydra-core releases
    the project pins (1.3.x; read in their source). A ``sys.exit`` of the task or of a
    callback (a diverged run's 1, a sweep's worst status from :class:`RunGuard`, an
    occupied directory's 2) is raised from our own frames and passes unchanged. With
    ``HYDRA_FULL_ERROR=1`` Hydra re-raises the exception instead: then the full
    traceback is printed and the status is the same. Should a future Hydra exit some
    other way, the status would only fall back to Hydra's 1 (tests/test_hydra_errors.py
    would say so).
    """

    @functools.wraps(main)
    def wrapped(*args: Any, **kwargs: Any) -> Any:
        try:
            return main(*args, **kwargs)
        except SystemExit as stop:
            reported = stop.__context__  # the exception Hydra's handler has just printed
            if stop.code != 1 or not isinstance(reported, Exception) or not _by_hydra(stop):
                raise
            status = _status_of(reported)
        except Exception as exc:  # re-raised by Hydra: HYDRA_FULL_ERROR=1 (or a debugger)
            if not show_traceback():
                raise  # under a debugger: leave it uncaught
            traceback.print_exc()
            reported, status = exc, _status_of(exc)
        if isinstance(reported, COMPOSITION_ERRORS):
            print(
                f"error: bad setting {_setting_named(reported)}: Hydra could not compose "
                "the config (above)",
                file=sys.stderr,
            )
        sys.exit(exit_code(status))

    return wrapped


def what_was_written(out_dir: str | Path) -> str:
    """What ``out_dir/metrics.json`` says (status, outputs), read back from the disk, for
    the line printed after a stopped or failed run: never "see metrics.json" when there
    is none."""
    path = Path(out_dir) / "metrics.json"
    try:
        metrics = json.loads(path.read_text())
    except FileNotFoundError:
        return f"no metrics.json was written in {Path(out_dir)}"
    except (OSError, ValueError) as exc:
        return f"{path} could not be read back: {exc}"
    outputs = ", ".join(metrics.get("outputs") or []) or "no other file"
    return f"{path} says status {metrics.get('status')} ({outputs})"


def interrupted_line(exc: BaseException) -> str:
    """The last line of a sweep stopped by ``exc`` (an interrupt)."""
    from rhonn_mj.runners.sweep_stop import SweepStopped

    if isinstance(exc, SweepStopped):
        return f"interrupted: {exc}"
    if _CURRENT_JOB:  # the basic launcher: the job this process was running
        num, out = _CURRENT_JOB[-1]
        return f"interrupted: the sweep stopped at job #{num}; {what_was_written(out)}"
    return "interrupted: the sweep stopped; no job was running in this process"


#: The job this process runs (number, output dir), set by RunGuard for the line above.
_CURRENT_JOB: list[tuple[int, Path]] = []

#: Set by RunGuard in a job's process that is not the sweep's own (a joblib worker, a
#: submitit job): there an interrupted job returns its status instead of stopping the
#: sweep, which the sweep's process stops itself (rhonn_mj.runners.sweep_stop).
_IN_WORKER: list[bool] = [False]


def job_in_worker() -> bool:
    """Whether this process runs a sweep's job for another process (the sweep's): an
    interrupted job then returns ``{"status": "interrupted"}``, as the launcher would
    otherwise take its exception for a failure and kill the other jobs."""
    return _IN_WORKER[0]


def _claim_or_exit(directory: Path, *, check_parents: bool) -> None:
    """Claim ``directory`` for this process, or exit 2 naming who holds it."""
    try:
        command = " ".join([Path(sys.argv[0]).name, *sys.argv[1:]])
        what = command if len(command) <= 120 else command[:117] + "..."
        claim_directory(directory, what=what, check_parents=check_parents)
    except DirectoryInUse as exc:
        report_setting_error(SettingError(f"the output directory {exc}"))
        sys.exit(EXIT_CODES["setting"])


def _refuse_other_tools(directory: Path, config: DictConfig) -> None:
    """A single run (``rhonn-run``) into a directory holding another tool's results (a
    fleet, a comparison, a tuning, figures): refused whatever ``overwrite`` says (it
    replaces a run's files only); the other tools check their own directories."""
    if str(OmegaConf.select(config, "hydra.job.name", default="")) != "run":
        return
    found = tool_outputs(directory, [tool for tool in TOOL_FILES if tool != "run"])
    if found:
        report_setting_error(
            SettingError(
                f"the output directory {str(directory)!r} holds another tool's results "
                f"({', '.join(found)}); choose another hydra.run.dir / hydra.sweep.dir"
            )
        )
        sys.exit(EXIT_CODES["setting"])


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


def _in_sweep(config: DictConfig) -> bool:
    return config.hydra.mode is not None and str(config.hydra.mode) == "RunMode.MULTIRUN"


def _job_status(job_return: Any) -> str:
    """A job's status: its returned dict's ``status``; ``ok`` for any other value it
    returned (a tuning objective); ``error`` if the task raised."""
    value = getattr(job_return, "_return_value", None)
    if isinstance(value, dict):
        return str(value.get("status", "error"))
    if getattr(job_return, "status", None) == JobStatus.COMPLETED:
        return "ok"
    return "error"


def guarded(method: Callable[..., None]) -> Callable[..., None]:
    """A guard callback's check that cannot be dropped: Hydra turns an exception raised
    in a callback into a warning and goes on, so the run would start unguarded. Here it
    ends the run before it starts, one line naming what failed, exit 2."""

    @functools.wraps(method)
    def wrapped(self, config: DictConfig, **kwargs: Any) -> None:
        try:
            method(self, config, **kwargs)
        except Exception as exc:
            if show_traceback():
                raise
            first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
            report_setting_error(SettingError(f"the run's settings could not be checked: {first}"))
            sys.exit(EXIT_CODES["setting"])

    return wrapped


def _job_tracking(job_return: Any) -> str | None:
    """A job's ``tracking`` verdict, if its returned dict has one."""
    value = getattr(job_return, "_return_value", None)
    return value.get("tracking") if isinstance(value, dict) else None


class RunGuard(Callback):
    """Refuse occupied output directories; exit a sweep with the worst job's code."""

    def __init__(self) -> None:
        # job output dir -> (job number, overrides, status), for the jobs run in this process
        self.jobs: dict[str, tuple[int, list[str], str]] = {}
        self.sweep_id = ""  # set before the jobs start; a worker's copy carries it
        self.poor: dict[str, tuple[int, list[str]]] = {}  # jobs that tracked poorly
        self.sweep_pid = 0  # the sweep's own process, likewise

    @guarded
    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        _claim_or_exit(Path(config.hydra.run.dir), check_parents=True)
        _refuse_other_tools(Path(config.hydra.run.dir), config)
        _refuse_or_clear(Path(config.hydra.run.dir), bool(config.get("overwrite", False)))

    def on_run_end(self, config: DictConfig, **kwargs: Any) -> None:
        release_directory(Path(config.hydra.run.dir))

    @guarded
    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        sweep = Path(config.hydra.sweep.dir)
        _claim_or_exit(sweep, check_parents=True)
        subs = sorted(p for p in sweep.iterdir() if p.is_dir())
        for sub in subs:  # a run still writing into what would be one of our jobs' dirs
            try:
                claim_directory(sub)
            except DirectoryInUse as exc:
                report_setting_error(SettingError(f"the sweep's job directory {exc}"))
                sys.exit(EXIT_CODES["setting"])
            release_directory(sub)
        for sub in [sweep, *subs]:
            _refuse_other_tools(sub, config)
            _refuse_or_clear(sub, bool(config.get("overwrite", False)))
        self.sweep_id = uuid.uuid4().hex
        self.sweep_pid = os.getpid()
        (sweep / sweep_stop.STOP_FILE).unlink(missing_ok=True)  # an earlier sweep's
        launcher = str(OmegaConf.select(config, "hydra.launcher._target_", default="") or "")
        if launcher.rpartition(".")[2] in sweep_stop.PARALLEL_LAUNCHERS:
            sweep_stop.install(sweep, self.sweep_id)  # stop signals, a job's death

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        try:
            sweep_stop.uninstall()
            self._report_sweep(config)
        finally:
            release_directory(Path(config.hydra.sweep.dir))

    @guarded
    def on_job_start(self, config: DictConfig, **kwargs: Any) -> None:
        if _in_sweep(config):  # the job's own dir, in the process (worker) that runs it
            out = Path(config.hydra.runtime.output_dir)
            _claim_or_exit(out, check_parents=False)
            record = dict(
                sweep=self.sweep_id,
                num=int(config.hydra.job.num),
                overrides=list(config.hydra.overrides.task),
            )
            sweep_stop.refuse_if_stopping(config.hydra.sweep.dir, out, record)
            _CURRENT_JOB[:] = [(record["num"], out)]
            _IN_WORKER[0] = bool(self.sweep_pid) and os.getpid() != self.sweep_pid

    def on_job_end(self, config: DictConfig, job_return: Any, **kwargs: Any) -> None:
        if not _in_sweep(config):
            return
        out = os.path.abspath(str(config.hydra.runtime.output_dir))
        release_directory(out)
        _CURRENT_JOB.clear()
        record = dict(
            sweep=self.sweep_id,
            num=int(config.hydra.job.num),
            overrides=list(job_return.overrides or []),
            status=_job_status(job_return),
        )
        if _job_tracking(job_return) == "poor":
            self.poor[out] = (record["num"], record["overrides"])
            record["tracking"] = "poor"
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
                    if record.get("tracking") == "poor":
                        self.poor[out] = (record["num"], record["overrides"])
        return jobs

    def _report_sweep(self, config: DictConfig) -> None:
        jobs = self._sweep_jobs(Path(config.hydra.sweep.dir))
        poor = sorted(self.poor.values())
        if poor:
            print(f"{len(poor)} job(s) ended ok but tracked POORLY:", file=sys.stderr)
            for num, overrides in poor:
                print(f"  #{num} tracking poor: {' '.join(overrides)}", file=sys.stderr)
        failed = sorted(job for job in jobs.values() if job[2] != "ok")
        if not failed:
            return
        print(f"{len(failed)} job(s) did not end ok:", file=sys.stderr)
        for num, overrides, status in failed:
            print(f"  #{num} {status}: {' '.join(overrides)}", file=sys.stderr)
        sys.exit(max(exit_code(status) for _, _, status in failed))
