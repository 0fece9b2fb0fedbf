"""A run's files: written whole or not at all, never a file that lies.

- Every output is written to a temporary name beside its final one and renamed into
  place (``os.replace``, atomic on POSIX), so a reader finds a complete file or none;
  a failure while writing removes the temporary file.
- ``metrics.json`` is written last, and its ``outputs`` entry lists the files that exist
  complete beside it; its ``status`` says how the run ended.
- SIGTERM (what schedulers and ``timeout`` send) and SIGHUP (a closed terminal) are
  turned into :class:`Terminated`, a ``KeyboardInterrupt``, so they take the path of
  Ctrl-C: the loop stops, what was recorded is written, the status is ``interrupted``.
  Only the first stop signal interrupts; later ones cannot cut the writing, and
  ``metrics.json`` is written with them held back (:func:`signals_deferred`).
- A directory that already holds a run is refused unless the user asks to overwrite;
  overwriting removes the old run's files first (``metrics.json`` first), so old results
  never stand beside a new run's config.
- A directory is owned for the whole life of the process writing into it
  (:func:`claim_directory`): a second writer (a run, a sweep, a job, a tool) into a
  directory that a live process claims is refused, with or without ``overwrite``. The
  claim is an advisory lock (``flock``) on ``.rhonn_mj.claim`` in the directory, so the
  kernel drops it when its process dies, however it dies (SIGKILL included): a claim left
  by a killed process is stale by construction and taken over.
"""

from __future__ import annotations

import atexit
import contextlib
import errno
import fcntl
import os
import signal
import threading
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

__all__ = [
    "RUN_FILES",
    "Terminated",
    "atomic_write",
    "STOP_SIGNALS",
    "terminate_as_interrupt",
    "signals_deferred",
    "raise_if_terminated",
    "existing_run",
    "clear_run",
    "CLAIM_FILE",
    "DirectoryInUse",
    "claim_directory",
    "release_directory",
    "claimed",
    "TOOL_FILES",
    "tool_outputs",
]

#: The files a run writes, in the order they are written (metrics.json last).
RUN_FILES = ("trajectory.npz", "run.rrd", "metrics.json")


class Terminated(KeyboardInterrupt):
    """SIGTERM, delivered as an interrupt: the run stops and keeps what it recorded."""


def temporary_name(path: Path) -> Path:
    """Where ``path`` is written before it is renamed into place (same directory, same
    suffix, so writers that look at the suffix behave)."""
    return path.with_name(f".{path.stem}.partial{path.suffix}")


@contextlib.contextmanager
def atomic_write(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path to write; rename it to ``path`` if the block succeeds.

    On any exception (a full disk, Ctrl-C) the temporary file is removed and the
    exception propagates; ``path`` is untouched.
    """
    path = Path(path)
    tmp = temporary_name(path)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text(path: str | Path, text: str) -> None:
    """``path.write_text(text)``, atomically, flushed to the disk before the rename."""
    with atomic_write(path) as tmp, open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())


#: The signals a user or a scheduler sends to stop a run: Ctrl-C, ``kill`` / a scheduler's
#: end of the time limit / ``docker stop``, a closed terminal.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)

#: Set by the handler of :func:`terminate_as_interrupt`: the signal is also
#: remembered, because an exception raised where Python cannot propagate it (inside a
#: ``__del__`` that runs while numba compiles, say) is printed and dropped.
_PENDING = threading.Event()
_RAISED = threading.Event()  # the block's interrupt was raised: later signals are ignored


def raise_if_terminated() -> None:
    """Raise :class:`Terminated` if a SIGTERM arrived whose interrupt was dropped
    (the loops call it between stretches of steps, so the run still stops)."""
    if _PENDING.is_set():
        _PENDING.clear()
        raise Terminated("terminated by signal SIGTERM")


def _interrupt(signum: int) -> KeyboardInterrupt:
    name = signal.Signals(signum).name
    if signum == signal.SIGINT:
        return KeyboardInterrupt(f"interrupted by signal {name}")
    return Terminated(f"terminated by signal {name}")


#: While :func:`signals_deferred` runs: the stop signal that arrived meanwhile (or None).
_DEFERRED: list[int | None] = []


@contextlib.contextmanager
def terminate_as_interrupt() -> Iterator[None]:
    """While the block runs, SIGINT, SIGTERM and SIGHUP (:data:`STOP_SIGNALS`) raise an
    interrupt in the main thread (:class:`Terminated` for the last two), once: a second
    stop signal (a second Ctrl-C, the scheduler's SIGTERM after a terminal's SIGINT to the
    process group) is ignored, so it cannot break the writing of what was recorded. A
    signal that must end the process at once is SIGKILL."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):  # noqa: ARG001
        if _RAISED.is_set():
            return
        if _DEFERRED:  # inside signals_deferred: raised when its block ends
            _DEFERRED[-1] = _DEFERRED[-1] or signum
            return
        _RAISED.set()
        _PENDING.set()
        raise _interrupt(signum)

    _PENDING.clear()
    _RAISED.clear()
    previous = {sig: signal.signal(sig, handler) for sig in STOP_SIGNALS}
    try:
        yield
    finally:
        for sig, before in previous.items():
            signal.signal(sig, before)
        _RAISED.clear()


@contextlib.contextmanager
def signals_deferred() -> Iterator[None]:
    """Hold the interrupt of a stop signal back while the block runs (a short write that
    must not be cut: metrics.json), under :func:`terminate_as_interrupt`; one that arrived
    meanwhile is raised when the block ends (if the block raised nothing else)."""
    _DEFERRED.append(None)
    try:
        yield
    finally:
        signum = _DEFERRED.pop()
    if signum is not None and not _RAISED.is_set():
        _RAISED.set()
        _PENDING.set()
        raise _interrupt(signum)


def existing_run(directory: str | Path) -> list[str]:
    """The run files (complete or partial) already in ``directory``."""
    d = Path(directory)
    found = [name for name in RUN_FILES if (d / name).exists()]
    found += [name for name in RUN_FILES if temporary_name(d / name).exists()]
    return found


def clear_run(directory: str | Path, *, log: Callable[[str], None] | None = None) -> None:
    """Remove a previous run's files from ``directory`` (metrics.json first)."""
    d = Path(directory)
    for name in reversed(RUN_FILES):
        for p in (d / name, temporary_name(d / name)):
            if p.exists():
                p.unlink()
                if log:
                    log(f"removed {p}")


#: The lock file of a claimed directory (:func:`claim_directory`).
CLAIM_FILE = ".rhonn_mj.claim"

#: directory (resolved) -> the open file descriptor holding its claim, in this process.
_CLAIMS: dict[Path, int] = {}


class DirectoryInUse(RuntimeError):
    """A directory that another live process has claimed (:func:`claim_directory`)."""


def _holder(path: Path) -> str:
    """Who holds the claim at ``path``, as its file says (pid and what it runs)."""
    try:
        text = path.read_text().strip()
    except OSError:
        text = ""
    return text or "another process"


def _locked_by_other(path: Path) -> bool:
    """Whether a live process other than this one's claims holds ``path``'s lock."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except OSError as exc:
        if exc.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
            return True
        raise
    finally:
        os.close(fd)
    return False


def claim_directory(directory: str | Path, *, what: str = "", check_parents: bool = False) -> Path:
    """Claim ``directory`` (created if missing) for this process until it exits or
    :func:`release_directory`; return its resolved path.

    Raises :class:`DirectoryInUse` naming the holder if a live process claims it already
    (or, with ``check_parents``, claims one of its parents: a sweep owns its jobs' dirs).
    Claiming a directory this process claims already is a no-op. ``what`` (say
    ``"run.py experiment=paper_sim1"``) is written into the claim for the message a second
    writer gets.
    """
    d = Path(directory).resolve()
    if d in _CLAIMS:
        return d
    if check_parents:
        for parent in d.parents:
            if parent not in _CLAIMS and _locked_by_other(parent / CLAIM_FILE):
                raise DirectoryInUse(
                    f"{str(d)!r} is inside {str(parent)!r}, which is in use by "
                    f"{_holder(parent / CLAIM_FILE)}; choose another output directory"
                )
    d.mkdir(parents=True, exist_ok=True)
    path = d / CLAIM_FILE
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            os.close(fd)
            if exc.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                raise DirectoryInUse(
                    f"{str(d)!r} is in use by {_holder(path)}; wait for it to end or "
                    "choose another output directory"
                ) from None
            raise
        # the holder before us may have removed the file between our open and our lock:
        # then we hold a lock on a name that no longer exists, and try again
        try:
            same = os.path.samestat(os.fstat(fd), os.stat(path))
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    label = f"pid {os.getpid()}" + (f" ({what})" if what else "")
    os.ftruncate(fd, 0)
    os.write(fd, (label + "\n").encode())
    if not _CLAIMS:
        atexit.unregister(_release_all)  # registered once however often claims come and go
        atexit.register(_release_all)
    _CLAIMS[d] = fd
    return d


def _release_all() -> None:
    """Release every claim of this process (at exit: the lock files go with it)."""
    for d in list(_CLAIMS):
        release_directory(d)


def release_directory(directory: str | Path) -> None:
    """Give up this process's claim of ``directory`` (no-op if it holds none)."""
    d = Path(directory).resolve()
    fd = _CLAIMS.pop(d, None)
    if fd is None:
        return
    with contextlib.suppress(OSError):
        (d / CLAIM_FILE).unlink()  # removed while locked: a waiting writer retries
    os.close(fd)


@contextlib.contextmanager
def claimed(directory: str | Path, *, what: str = "") -> Iterator[Path]:
    """:func:`claim_directory` for the block (parents checked); released after it unless
    this process held the claim already (an entry point's, around its run)."""
    d = Path(directory).resolve()
    held = d in _CLAIMS
    claim_directory(d, what=what, check_parents=True)
    try:
        yield d
    finally:
        if not held:
            release_directory(d)


#: The files each tool writes into its output directory (glob patterns), so that no tool
#: writes into a directory that holds another's results (:func:`tool_outputs`).
TOOL_FILES = {
    "run": RUN_FILES,
    "fleet": ("fleet.json", "fleet.npz", "fleet.png", "fleet.rrd"),
    "compare": ("comparison.rows.jsonl", "comparison.csv", "comparison.md", "comparison.png"),
    "tune": ("trial.json", "optimization_results.yaml"),
    "equal_budget": ("tuned.yaml",),
    "figures": ("tracking.png", "observer_error_x*.png"),
}


def tool_outputs(directory: str | Path, tools: Iterable[str] | None = None) -> list[str]:
    """The outputs of ``tools`` (default: every tool of :data:`TOOL_FILES`) already in
    ``directory``, complete or partial (their temporary names), sorted."""
    d = Path(directory)
    if not d.is_dir():
        return []
    found = set()
    for tool in TOOL_FILES if tools is None else tools:
        for pattern in TOOL_FILES[tool]:
            for p in [*d.glob(pattern), *d.glob(temporary_name(Path(pattern)).name)]:
                found.add(p.name)
    return sorted(found)
