"""A markdown table of the runs of a sweep (or of any run dirs), and the same as a CSV.

    rhonn-run -m experiment=heli_course plant=heli_yaw_light,heli_yaw \
        recording=off hydra.sweep.dir=multirun/heli
    rhonn-summarize multirun/heli [--unit deg|mrad|rad|m|mm|um] [--csv PATH [--force]]

One row per run dir holding a ``metrics.json``. Columns: the run dir (relative to the
directory given); one column per *swept setting*, each Hydra override (from
``.hydra/overrides.yaml``) whose value differs across the runs (the overrides every run
shares are listed once above the table); the experiment and controller presets the run
used (Hydra's choices in ``.hydra/hydra.yaml``, else the run's ``experiment=`` /
``controller=`` overrides, else ``-``); the controller kind; status (``ok, POOR`` for a
run that ended ok but did not track: ``tracking: poor``); RMS and max tracking error after
``t_start`` in the runs' unit (default mrad for rad, mm for m; ``--unit`` another of the
same quantity); the saturation fraction; and the supervisor-active fraction where the
controller has one (the RHONN's). A value a run does not have (a diverged run's errors)
shows as a dash in the table and as an empty cell in the CSV.

``--csv PATH`` also writes the table as CSV (the same columns; errors in the shown unit
at full precision, fractions as fractions), atomically (:func:`rhonn_mj.files.atomic_write`).
An existing ``PATH`` is refused (exit status 2, before anything is read) unless ``--force``.

The table goes to stdout, or with ``--out FILE`` to FILE (written atomically). An
existing ``--out`` or ``--csv`` file is refused unless ``--overwrite`` (or ``--force``).
A directory that does not exist is one line and exit status 2; an unreadable
``metrics.json`` (or ``.hydra/overrides.yaml``) is a warning line naming it and a row
saying ``unreadable``, and the exit status is then 2.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from rhonn_mj.files import atomic_write, write_text
from rhonn_mj.sim.units import SCALES, scale, shown_unit

#: overrides that never make a column: where a run writes, not what it computes
IGNORED = ("recording", "hydra")
#: the preset choices shown for every run (Hydra config groups)
PRESET_GROUPS = ("experiment", "controller")


def _first(exc: BaseException) -> str:
    return (str(exc).strip().splitlines() or [type(exc).__name__])[0]


def _overrides(run_dir: Path) -> list[str]:
    """The run's Hydra overrides ([] if it has none or they are unreadable: a warning
    names the file)."""
    path = run_dir / ".hydra" / "overrides.yaml"
    if not path.exists():
        return []
    try:
        found = yaml.safe_load(path.read_text())
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        print(f"warning: {path}: unreadable ({_first(exc)})", file=sys.stderr)
        return []
    if not isinstance(found, list):
        print(f"warning: {path}: not a list of overrides", file=sys.stderr)
        return []
    return [str(o) for o in found]


@dataclass
class Run:
    """One run dir: where it is, its overrides (``key -> value``), its preset choices and
    its metrics."""

    name: str
    overrides: dict[str, str]
    presets: dict[str, str]
    metrics: dict = field(default_factory=dict)

    @property
    def label(self) -> str:
        """The run's overrides as one string (``rows``' label, as before)."""
        return " ".join(f"{k}={v}" for k, v in self.overrides.items()) or self.name


def _fail(message: str):
    print(f"error: {message}", file=sys.stderr)
    raise SystemExit(2)


def _split(override: str) -> tuple[str, str]:
    key, _, value = override.partition("=")
    return key.lstrip("+~"), value


def _presets(run_dir: Path, overrides: dict[str, str]) -> dict[str, str]:
    choices: dict = {}
    hydra_file = run_dir / ".hydra" / "hydra.yaml"
    if hydra_file.exists():
        try:
            choices = (yaml.safe_load(hydra_file.read_text()) or {}).get("hydra", {})
            choices = choices.get("runtime", {}).get("choices", {}) or {}
        except (OSError, yaml.YAMLError, AttributeError):
            choices = {}
    return {g: str(choices.get(g) or overrides.get(g) or "-") for g in PRESET_GROUPS}


def runs(paths: list[Path]) -> list[Run]:
    """Every run under ``paths`` (sorted by path); an unreadable metrics.json is a run
    with status ``unreadable`` (and the reason on stderr), not a crash. A sweep's job
    that wrote no metrics.json (a bad setting, a job stopped before its loop) is a row
    too, with the status its ``.hydra/job_status.json`` records: a table never leaves a
    failed job out."""
    found = []
    for path in paths:
        if not path.exists():
            _fail(f"{path}: no such directory")
        files = {f.parent: f for f in path.rglob("metrics.json")}
        for status_file in path.rglob("job_status.json"):
            run_dir = status_file.parent.parent
            if status_file.parent.name == ".hydra" and run_dir not in files:
                files[run_dir] = status_file
        for run_dir, metrics_file in sorted(files.items()):
            listed = _overrides(run_dir)
            overrides = dict(_split(str(o)) for o in listed)
            overrides = {k: v for k, v in overrides.items() if not k.startswith(IGNORED)}
            name = run_dir.relative_to(path).as_posix() if run_dir != path else path.name
            try:
                metrics = json.loads(metrics_file.read_text())
                if not isinstance(metrics, dict) or not isinstance(metrics.get("status"), str):
                    raise ValueError("not a run's metrics (no status)")
            except (OSError, UnicodeDecodeError, ValueError) as exc:
                print(f"warning: {metrics_file}: unreadable ({_first(exc)})", file=sys.stderr)
                metrics = {"status": "unreadable"}
            if metrics_file.name == "job_status.json":  # the job's outcome, no metrics
                metrics = {"status": str(metrics.get("status", "unreadable"))}
            found.append(Run(name, overrides, _presets(run_dir, overrides), metrics))
    return found


def rows(paths: list[Path]) -> list[tuple[str, dict]]:
    """(label, metrics) of every run under ``paths``: the label is the run's overrides
    (without ``recording``/``hydra``) as one string, or its dir's name."""
    return [(r.label, r.metrics) for r in runs(paths)]


def swept(found: list[Run]) -> tuple[list[str], dict[str, str]]:
    """The settings that vary across ``found`` (in the order they first appear) and the
    overrides every run shares (``key -> value``)."""
    keys: list[str] = []
    for r in found:
        keys += [k for k in r.overrides if k not in keys]
    varying = [k for k in keys if len({r.overrides.get(k) for r in found}) > 1]
    common = {k: found[0].overrides[k] for k in keys if k not in varying}
    return varying, common


def _times(value, k: float):
    return None if value is None else value * k


def _scaled(value, k: float) -> str:
    return "-" if value is None else f"{value * k:.3g}"


def _percent(value) -> str:
    return "-" if value is None else f"{value:.2%}"


def table(found: list[Run], shown: str, factors: dict[str, float]) -> tuple[list, list]:
    """(header, rows) of the summary; cells are raw values (None where a run has none)."""
    varying, _ = swept(found)
    varying = [k for k in varying if k not in PRESET_GROUPS]
    header = ["run", *varying, "experiment", "controller preset", "controller", "status"]
    header += [f"RMS error [{shown}]", f"max error [{shown}]", "saturated", "supervisor active"]
    out = []
    for r in found:
        m = r.metrics
        k = factors.get(m.get("unit") or "rad", 1.0)
        status = m.get("status", "unreadable") + (", POOR" if m.get("tracking") == "poor" else "")

        out.append(
            [r.name, *(r.overrides.get(key, "-") for key in varying)]
            + [r.presets["experiment"], r.presets["controller"], m.get("controller", "rhonn")]
            + [status, _times(m.get("rms_tracking_error"), k)]
            + [_times(m.get("max_tracking_error"), k)]
            + [m.get("saturation_fraction"), m.get("supervisor_active_fraction")]
        )
    return header, out


def markdown(header: list, body: list) -> list[str]:
    """The table as markdown lines: errors to 3 significant digits, fractions in %."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in body:
        cells = [*map(str, row[:-4]), _scaled(row[-4], 1.0), _scaled(row[-3], 1.0)]
        cells += [_percent(row[-2]), _percent(row[-1])]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def write_csv(path: Path, header: list, body: list) -> None:
    """The table as CSV at ``path``, atomically (a failed write leaves nothing)."""
    with atomic_write(path) as tmp, open(tmp, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows([["" if v is None else v for v in row] for row in body])


def main(argv: list[str] | None = None) -> None:
    """``rhonn-summarize DIR... [--unit U] [--out FILE] [--csv PATH] [--overwrite]``
    (``argv``: default ``sys.argv[1:]``); a missing input or an occupied output: one
    line, exit status 2."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path)
    parser.add_argument("--unit", choices=sorted(SCALES), default=None)
    parser.add_argument("--csv", type=Path, default=None, help="also write the table as CSV")
    parser.add_argument("--out", type=Path, default=None, help="write the table to this file")
    parser.add_argument(
        "--overwrite", "--force", action="store_true", help="replace an existing --out or --csv"
    )
    args = parser.parse_args(argv)
    for name in ("out", "csv"):
        path = getattr(args, name)
        if path is None:
            continue
        if path.exists() and not args.overwrite:
            _fail(f"--{name}: {str(path)!r} exists; choose another or pass --overwrite")
        if not path.parent.is_dir():
            _fail(f"--{name}: {path.parent} is not a directory")
    found = runs(args.dirs)
    if not found:
        _fail(f"no metrics.json under {', '.join(map(str, args.dirs))}")
    units = {r.metrics.get("unit") or "rad" for r in found if "rms_tracking_error" in r.metrics}
    if len(units) > 1:
        _fail(f"the runs are in different units {sorted(units)}; one table each")
    shown = shown_unit(next(iter(units), "rad"), args.unit)
    try:
        factors = {u: scale(u, shown) for u in units}
    except ValueError as exc:  # runs in m and in rad, or --unit deg for runs in m
        _fail(f"--unit: {exc}")
    header, body = table(found, shown, factors)
    _, common = swept(found)
    lines = []
    if common:
        lines += ["Every run: " + " ".join(f"`{k}={v}`" for k, v in common.items()), ""]
    text = "\n".join([*lines, *markdown(header, body)]) + "\n"
    if args.out is None:
        print(text, end="")
    else:
        write_text(args.out, text)
        print(f"wrote {args.out}")
    if args.csv is not None:
        write_csv(args.csv, header, body)
        print(f"wrote {args.csv}")
    unreadable = sum(r.metrics.get("status") == "unreadable" for r in found)
    if unreadable:
        _fail(f"{unreadable} metrics.json unreadable (named above)")


if __name__ == "__main__":
    main()
