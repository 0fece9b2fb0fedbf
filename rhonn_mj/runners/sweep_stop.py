"""Stopping a parallel sweep (joblib, submitit_local) without losing or misreporting a job.

With the basic launcher a sweep is one process and a stop signal takes the path of a
single run (:func:`rhonn_mj.files.terminate_as_interrupt`). With the joblib launcher
(loky worker processes) and submitit's local launcher (a process per job), the jobs run
in other processes, and on an exception in the sweep's process the launcher kills them:
joblib's Parallel kills its workers at once, so the jobs that were running lost
everything but ``.hydra/``; a SIGTERM to the sweep's process left them orphaned; a killed
worker ended the sweep with the launcher's 35-71 line traceback, naming no job.

:class:`SweepStopper`, installed by :class:`rhonn_mj.runners.exit_status.RunGuard` in the
sweep's process for these two launchers, handles SIGINT, SIGTERM and SIGHUP there:

1. it writes :data:`STOP_FILE` into the sweep directory: a job that starts after it does
   not run (:func:`refuse_if_stopping`, from the job's own process);
2. it sends SIGTERM to the process of every running job (the pid in the job directory's
   claim, :func:`rhonn_mj.files.claim_directory`; only processes descended from the
   sweep's), which then stops and writes what it recorded with status ``interrupted``
   (a Ctrl-C to the process group reached them already; a second signal is ignored by a
   run, so it cannot cut its writing);
3. it waits, up to :data:`GRACE_S` seconds (a second stop signal ends the wait), until no
   job directory is claimed by a live process; a job still running then is killed;
4. it marks every job directory that holds no ``metrics.json``: its
   ``.hydra/job_status.json`` says ``interrupted`` and why nothing is recorded; it prints
   one line per job that did not end ``ok``; then it raises :class:`SweepStopped` (a
   ``KeyboardInterrupt``: exit 130, one line, no traceback).

A job process that dies (SIGKILL, out of memory) leaves its claim file behind, unlocked:
on the SIGCHLD of the worker's death (joblib) or of its submitit controller's exit, the
sweep's process names the job (number, overrides, pid), stops the others as above and
exits with status 3 (``error``) without the launcher's traceback.

So each job that was running writes its files with status ``interrupted`` (the choice
made here), and a directory that could not (a job killed, or never started) is marked so
that nothing in it lies: it holds no ``metrics.json``, and its job status says so.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rhonn_mj.files import CLAIM_FILE, STOP_SIGNALS, _locked_by_other, write_text

__all__ = [
    "GRACE_S",
    "STOP_FILE",
    "SweepStopped",
    "SweepStopper",
    "install",
    "refuse_if_stopping",
    "uninstall",
]

#: Written into the sweep directory when the sweep is stopping: no job starts after it.
STOP_FILE = ".rhonn_mj.stop"

#: How long the sweep's process waits for its running jobs to write what they recorded
#: after a stop signal (a stopped run skips the truth's evaluation and writes in about a
#: second; a scheduler's grace period is often 10 s, SLURM's KillWait 30 s).
GRACE_S = 8.0

#: The launchers whose jobs run in local processes of this sweep (``hydra.launcher._target_``).
PARALLEL_LAUNCHERS = ("JoblibLauncher", "LocalLauncher")

_JOB_STATUS = Path(".hydra") / "job_status.json"


class SweepStopped(KeyboardInterrupt):
    """A parallel sweep stopped by a signal, its jobs' files kept or marked."""


@dataclass
class _Job:
    path: Path
    num: int | None
    overrides: list[str]

    def label(self) -> str:
        num = "?" if self.num is None else self.num
        return f"#{num} ({' '.join(self.overrides) or 'no overrides'})"


def _job(path: Path) -> _Job:
    """The job of directory ``path``: its number and overrides, from its ``.hydra/``."""
    import yaml

    num, overrides = None, []
    with contextlib.suppress(OSError, ValueError, yaml.YAMLError, TypeError, AttributeError):
        overrides = [str(o) for o in yaml.safe_load((path / ".hydra/overrides.yaml").read_text())]
    with contextlib.suppress(OSError, ValueError, yaml.YAMLError, TypeError, AttributeError):
        num = int(yaml.safe_load((path / ".hydra/hydra.yaml").read_text())["hydra"]["job"]["num"])
    if num is None:
        with contextlib.suppress(ValueError):
            num = int(path.name)
    return _Job(path, num, overrides)


def _claim_pid(path: Path) -> int | None:
    """The pid written in the claim file of ``path`` (``pid N (...)``), None if none."""
    try:
        word = (path / CLAIM_FILE).read_text().split()
    except OSError:
        return None
    return int(word[1]) if len(word) > 1 and word[0] == "pid" and word[1].isdigit() else None


def _status(path: Path) -> str | None:
    """The status the job's ``metrics.json`` says, None if it has none (or unreadable)."""
    try:
        return str(json.loads((path / "metrics.json").read_text()).get("status"))
    except (OSError, ValueError, AttributeError):
        return None


def _descendants() -> set[int]:
    """The pids of this process's descendants (psutil, a dependency of rerun-sdk)."""
    try:
        import psutil

        return {p.pid for p in psutil.Process().children(recursive=True)}
    except Exception:  # psutil missing or failing: signal nobody rather than a stranger
        return set()


def refuse_if_stopping(sweep_dir: str | Path, job_dir: str | Path, record: dict) -> None:
    """In a job's process, before its task: if the sweep is stopping (:data:`STOP_FILE`),
    mark the job not started and raise ``KeyboardInterrupt`` (the job does not run)."""
    if not (Path(sweep_dir) / STOP_FILE).exists():
        return
    _mark(Path(job_dir), record, "not started: the sweep was stopping")
    raise KeyboardInterrupt("the sweep was stopping; this job did not start")


def _mark(path: Path, record: dict, note: str, status: str = "interrupted") -> None:
    """Write the job status of a job directory that holds no run (``note``: why)."""
    with contextlib.suppress(OSError):
        file = path / _JOB_STATUS
        file.parent.mkdir(parents=True, exist_ok=True)
        write_text(file, json.dumps({**record, "status": status, "note": note}) + "\n")


class SweepStopper:
    """The stop-signal and child-death handlers of a parallel sweep's own process
    (module docstring)."""

    def __init__(self, sweep_dir: str | Path, sweep_id: str = "") -> None:
        self.sweep = Path(sweep_dir).resolve()
        self.sweep_id = sweep_id
        self._previous: dict[int, Any] = {}
        self._stopping = False
        self._force = False
        self._dead_jobs: set[Path] = set()

    # ---------------------------------------------------------------- installation
    def install(self) -> None:
        (self.sweep / STOP_FILE).unlink(missing_ok=True)
        for sig in (*STOP_SIGNALS, signal.SIGCHLD):
            self._previous[sig] = signal.signal(sig, self._handle)

    def uninstall(self) -> None:
        for sig, before in self._previous.items():
            signal.signal(sig, before)
        self._previous = {}

    # ---------------------------------------------------------------- the handlers
    def _handle(self, signum: int, frame: Any) -> None:  # noqa: ARG002
        if self._stopping:
            if signum != signal.SIGCHLD:
                self._force = True  # a second stop signal: do not wait any longer
            return
        if signum == signal.SIGCHLD:
            dead = [d for d in self._job_dirs() if self._dead(d)]
            if not dead:
                return  # a worker or a job that ended normally
            self._stopping = True
            self._dead_jobs = set(dead)
            for d in dead:
                pid = _claim_pid(d)
                print(
                    f"error: sweep job {_job(d).label()} died: its process"
                    f"{'' if pid is None else f' (pid {pid})'} ended without writing its "
                    "files (killed?); the sweep stops",
                    file=sys.stderr,
                )
            self._stop()
            sys.exit(3)
        self._stopping = True
        name = signal.Signals(signum).name
        print(
            f"{name}: stopping the sweep; its running jobs write what they recorded "
            f"(up to {GRACE_S:g} s; a second signal stops at once)",
            file=sys.stderr,
        )
        self._stop()
        raise SweepStopped(
            "the sweep stopped; the jobs above did not end ok, each one's files say so"
        )

    # ---------------------------------------------------------------- the stop
    def _job_dirs(self) -> list[Path]:
        if not self.sweep.is_dir():
            return []
        return sorted(
            p.parent
            for p in self.sweep.rglob(".hydra")
            if p.is_dir() and ".submitit" not in p.parts
        )

    @staticmethod
    def _ended(path: Path) -> bool:
        """The job wrote how it ended (metrics.json, or its job status)."""
        return (path / "metrics.json").exists() or (path / _JOB_STATUS).exists()

    def _dead(self, path: Path) -> bool:
        """A job whose process died holding the claim before it wrote how it ended: the
        claim file is there, unlocked (an interrupted job's process may exit without
        releasing its claim, but it wrote its metrics.json first)."""
        claim = path / CLAIM_FILE
        return claim.exists() and not _locked_by_other(claim) and not self._ended(path)

    def _running(self) -> dict[Path, int | None]:
        return {
            d: _claim_pid(d)
            for d in self._job_dirs()
            if _locked_by_other(d / CLAIM_FILE) and not self._ended(d)
        }

    def _signal(self, pids: set[int | None], sig: int) -> None:
        ours = _descendants()
        for pid in pids:
            if pid is not None and pid in ours:
                with contextlib.suppress(ProcessLookupError, PermissionError):
                    os.kill(pid, sig)

    def _stop(self) -> None:
        with contextlib.suppress(OSError):
            (self.sweep / STOP_FILE).touch()
        self._signal(set(self._running().values()), signal.SIGTERM)
        deadline = time.monotonic() + GRACE_S
        running = self._running()
        while running and not self._force and time.monotonic() < deadline:
            time.sleep(0.05)
            running = self._running()
        killed = set(running)
        if running:
            self._signal(set(running.values()), signal.SIGKILL)
            end = time.monotonic() + 5.0
            while self._running() and time.monotonic() < end:
                time.sleep(0.05)
        self._report(killed)

    def _report(self, killed: set[Path]) -> None:
        lines = []
        for d in self._job_dirs():
            job = _job(d)
            status = _status(d)
            if status == "ok":
                continue
            if status is not None:
                lines.append(f"  {job.label()}: {status}, its files kept (metrics.json)")
                continue
            record = dict(sweep=self.sweep_id, num=job.num, overrides=job.overrides)
            if d in self._dead_jobs:  # named already, on its own line
                _mark(d, record, "nothing recorded: its process died", status="error")
                continue
            try:
                previous = json.loads((d / _JOB_STATUS).read_text())
            except (OSError, ValueError):
                previous = {}
            if previous.get("note"):
                note = str(previous["note"])
            elif d in killed:
                note = f"nothing recorded: killed after the {GRACE_S:g} s grace"
            elif (d / CLAIM_FILE).exists():
                note = "nothing recorded: its process ended before it wrote its files"
            else:
                note = "nothing recorded: the sweep stopped before the job's run started"
            _mark(d, record, note)
            lines.append(f"  {job.label()}: interrupted, {note}")
        if lines:
            print(f"{len(lines)} job(s) did not end ok:", file=sys.stderr)
            print("\n".join(lines), file=sys.stderr)


#: The stopper of this process's sweep (module level: a RunGuard is pickled to workers).
_STOPPER: SweepStopper | None = None


def install(sweep_dir: str | Path, sweep_id: str = "") -> None:
    """Install a :class:`SweepStopper` for the sweep in ``sweep_dir`` (main thread only)."""
    global _STOPPER
    import threading

    if threading.current_thread() is not threading.main_thread():
        return
    uninstall()
    _STOPPER = SweepStopper(sweep_dir, sweep_id)
    _STOPPER.install()


def uninstall() -> None:
    """Restore the handlers :func:`install` replaced (no-op without one)."""
    global _STOPPER
    if _STOPPER is not None:
        _STOPPER.uninstall()
        _STOPPER = None
