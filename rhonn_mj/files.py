"""A run's files: written whole or not at all, never a file that lies.

- Every output is written to a temporary name beside its final one and renamed into
  place (``os.replace``, atomic on POSIX), so a reader finds a complete file or none;
  a failure while writing removes the temporary file.
- ``metrics.json`` is written last, and its ``outputs`` entry lists the files that exist
  complete beside it; its ``status`` says how the run ended.
- SIGTERM (what schedulers and ``timeout`` send) is turned into :class:`Terminated`, a
  ``KeyboardInterrupt``, so it takes the path of Ctrl-C: the loop stops, what was
  recorded is written, the status is ``interrupted``.
- A directory that already holds a run is refused unless the user asks to overwrite;
  overwriting removes the old run's files first (``metrics.json`` first), so old results
  never stand beside a new run's config.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
from collections.abc import Callable, Iterator
from pathlib import Path

__all__ = [
    "RUN_FILES",
    "Terminated",
    "atomic_write",
    "terminate_as_interrupt",
    "existing_run",
    "clear_run",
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


@contextlib.contextmanager
def terminate_as_interrupt() -> Iterator[None]:
    """While the block runs, SIGTERM raises :class:`Terminated` in the main thread."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):  # noqa: ARG001
        raise Terminated(f"terminated by signal {signal.Signals(signum).name}")

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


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
