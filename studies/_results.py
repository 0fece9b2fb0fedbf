"""Results files: writing them with provenance, reading them back with a one-line error.

A results file is JSON::

    {"study": NAME, "format": 1, "complete": true, "command": ..., "claim": ...,
     "provenance": {"commit", "dirty", "date", "python", "packages", "machine", "wall_s"},
     "runs": [{"label", "overrides", "seed", "metrics": {...}}, ...]}

It is written whole (a temporary name, then renamed). :func:`load` raises
:class:`ResultsError` naming the file when it is missing, not JSON (truncated), of
another format or study, or incomplete; :func:`staleness` says, in one line, when the
code it was made from (``rhonn_mj/``, ``conf/``, ``models/``, the study's script) differs
from the working tree's.
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import tempfile
import time
from importlib import metadata
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
FORMAT = 1
#: what a study's numbers depend on: a change here since the results' commit makes them stale
SOURCES = ("rhonn_mj", "conf", "models")
PACKAGES = ("rhonn_mj", "numpy", "scipy", "mujoco", "numba", "hydra-core", "omegaconf")


class ResultsError(ValueError):
    """A results file that cannot be rendered (missing, truncated, of another study)."""


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(
            ["git", *args], cwd=ROOT, capture_output=True, text=True, check=True, timeout=30
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip()


def provenance(study_file: str | Path, *, wall_s: float | None = None) -> dict[str, Any]:
    """Commit (and whether the sources differ from it), date, Python, package versions,
    machine (for timings) and the study's wall time [s]."""
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    rel = Path(study_file).resolve().relative_to(ROOT).as_posix()
    status = _git("status", "--porcelain", "--", *SOURCES, rel)
    return {
        "commit": _git("rev-parse", "HEAD"),
        "dirty": bool(status) if status is not None else None,
        "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "python": platform.python_version(),
        "packages": versions,
        "machine": {
            "system": platform.system(),
            "machine": platform.machine(),
            "processor": platform.processor() or None,
            "cpus": os.cpu_count(),
        },
        "wall_s": None if wall_s is None else round(wall_s, 1),
    }


def path_of(name: str) -> Path:
    return RESULTS / f"{name}.json"


def _rel(path: Path) -> str:
    try:
        return path.relative_to(ROOT).as_posix()
    except ValueError:
        return str(path)


def differences(committed: list[dict], fresh: list[dict], *, rtol: float = 0.0) -> list[str]:
    """One line per value of ``fresh`` runs that differs from the ``committed`` runs of the
    same label (exactly with ``rtol=0``: the loop is deterministic)."""
    out = []
    by_label = {run["label"]: run for run in committed}

    def walk(a, b, where):
        if isinstance(a, dict) and isinstance(b, dict):
            for key in sorted(set(a) | set(b)):
                walk(a.get(key), b.get(key), f"{where}.{key}")
        elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
            for i, (x, y) in enumerate(zip(a, b, strict=True)):
                walk(x, y, f"{where}[{i}]")
        elif isinstance(a, float) and isinstance(b, float):
            if (a != b) if rtol == 0 else abs(a - b) > rtol * max(abs(a), abs(b)):
                out.append(f"{where}: committed {a!r}, now {b!r}")
        elif a != b:
            out.append(f"{where}: committed {a!r}, now {b!r}")

    for run in fresh:
        label = run["label"]
        if label not in by_label:
            out.append(f"{label}: not in the committed results")
            continue
        walk(by_label[label], run, label)
    return out


def write(name: str, payload: dict[str, Any]) -> Path:
    """Write ``results/<name>.json`` whole: to a temporary name, then renamed into place."""
    RESULTS.mkdir(exist_ok=True)
    data = {"study": name, "format": FORMAT, "complete": True, **payload}
    text = json.dumps(data, indent=1, sort_keys=False) + "\n"
    fd, tmp = tempfile.mkstemp(dir=RESULTS, prefix=f".{name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path_of(name))
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path_of(name)


def load(name: str) -> dict[str, Any]:
    """The results of study ``name``; :class:`ResultsError` in one line otherwise."""
    path = path_of(name)
    rel = _rel(path)
    if not path.exists():
        raise ResultsError(f"{rel}: missing; run python -m studies.{name}")
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ResultsError(
            f"{rel}: not valid JSON (truncated?) at line {exc.lineno}; "
            f"re-run python -m studies.{name}"
        ) from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ResultsError(f"{rel}: not a results file of format {FORMAT}")
    if data.get("study") != name:
        raise ResultsError(f"{rel}: holds study {data.get('study')!r}, expected {name!r}")
    if data.get("complete") is not True or not isinstance(data.get("runs"), list):
        raise ResultsError(f"{rel}: incomplete (no 'complete': true or no runs)")
    return data


def staleness(name: str, data: dict[str, Any], study_file: str | None = None) -> str | None:
    """One line when the results were made from other code than the working tree's, else None."""
    rel = _rel(path_of(name))
    prov = data.get("provenance") or {}
    commit = prov.get("commit")
    if prov.get("dirty"):
        return f"{rel}: made from uncommitted changes of commit {str(commit)[:10]}"
    if commit is None:
        return f"{rel}: no commit recorded"
    paths = [*SOURCES, "studies/_experiments.py", *([study_file] if study_file else [])]
    changed = _git("diff", "--name-only", commit, "--", *paths)
    if changed is None:
        return None  # no git here (an installed copy): nothing to compare against
    if changed:
        files = changed.splitlines()
        return (
            f"{rel}: made at commit {commit[:10]}; {len(files)} source file(s) changed since "
            f"(e.g. {files[0]}); re-run python -m studies.{name}"
        )
    return None
