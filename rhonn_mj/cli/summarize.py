"""A markdown table of the runs of a sweep (or of any run dirs).

    rhonn-run -m experiment=heli_course plant=heli_yaw_light,heli_yaw \
        recording=off hydra.sweep.dir=multirun/heli
    rhonn-summarize multirun/heli [--unit deg|mrad|rad|m|mm|um]

One row per run dir holding a ``metrics.json``: the Hydra overrides of the run (from
``.hydra/overrides.yaml``), the controller kind, status (``ok, POOR`` for a run that
ended ok but did not track: ``tracking: poor``), RMS and max tracking error after
``t_start`` in the runs' unit (default mrad for rad, mm for m; ``--unit`` another of the
same quantity), the saturation fraction, and the supervisor-active fraction where the
controller has one (the RHONN's); a value a run does not have (a diverged run's errors)
shows as a dash.

The table goes to stdout, or with ``--out FILE`` to FILE (written atomically; an
existing FILE is refused unless ``--overwrite``). A directory that does not exist is one
line and exit status 2; an unreadable ``metrics.json`` (or ``.hydra/overrides.yaml``) is
a warning line naming it and a row saying ``unreadable``, and the exit status is then 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import yaml

from rhonn_mj.files import write_text
from rhonn_mj.sim.units import SCALES, scale, shown_unit


class SummaryError(ValueError):
    """A missing input or an occupied output: one line naming it."""


def _first(exc: BaseException) -> str:
    return (str(exc).strip().splitlines() or [type(exc).__name__])[0]


def _overrides(metrics: Path) -> list[str]:
    """The run's Hydra overrides (its directory's name if it has none or they are
    unreadable: a warning names the file)."""
    path = metrics.parent / ".hydra" / "overrides.yaml"
    if not path.exists():
        return [metrics.parent.name]
    try:
        found = yaml.safe_load(path.read_text())
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        print(f"warning: {path}: unreadable ({_first(exc)})", file=sys.stderr)
        return [metrics.parent.name]
    if not isinstance(found, list):
        print(f"warning: {path}: not a list of overrides", file=sys.stderr)
        return [metrics.parent.name]
    return [str(o) for o in found]


def rows(paths: list[Path]) -> list[tuple[str, dict]]:
    """(label, metrics) of every run under ``paths``; an unreadable metrics.json is a
    row with status ``unreadable`` (and the reason on stderr), not a crash."""
    found = []
    for path in paths:
        if not path.exists():
            raise SummaryError(f"{path}: no such directory")
        for metrics in sorted(path.rglob("metrics.json")):
            overrides = _overrides(metrics)
            label = " ".join(o for o in overrides if not o.startswith(("recording", "hydra")))
            try:
                m = json.loads(metrics.read_text())
                if not isinstance(m, dict) or not isinstance(m.get("status"), str):
                    raise ValueError("not a run's metrics (no status)")
                found.append((label, m))
            except (OSError, UnicodeDecodeError, ValueError) as exc:
                print(f"warning: {metrics}: unreadable ({_first(exc)})", file=sys.stderr)
                found.append((label, {"status": "unreadable"}))
    return found


def _scaled(value, k: float) -> str:
    return "-" if value is None else f"{value * k:.3g}"


def _percent(value) -> str:
    return "-" if value is None else f"{value:.2%}"


def table(found: list[tuple[str, dict]], unit: str | None = None) -> str:
    """The markdown table of ``found`` (:func:`rows`), errors in ``unit`` (default: the
    runs' shown unit); SummaryError for runs in different units or a unit they cannot
    be shown in."""
    units = {m.get("unit") or "rad" for _, m in found if "rms_tracking_error" in m}
    if len(units) > 1:
        raise SummaryError(f"the runs are in different units {sorted(units)}; one table each")
    shown = shown_unit(next(iter(units), "rad"), unit)
    try:
        factors = {u: scale(u, shown) for u in units}
    except ValueError as exc:  # runs in m and in rad, or --unit deg for runs in m
        raise SummaryError(f"--unit: {exc}") from None
    lines = [
        f"| run | controller | status | RMS error [{shown}] | max error [{shown}] "
        "| saturated | supervisor active |",
        "|---|---|---|---|---|---|---|",
    ]
    for label, m in found:
        k = factors.get(m.get("unit") or "rad", 1.0)
        status = m["status"] + (", POOR" if m.get("tracking") == "poor" else "")
        lines.append(
            f"| {label} | {m.get('controller', 'rhonn')} | {status} "
            f"| {_scaled(m.get('rms_tracking_error'), k)} "
            f"| {_scaled(m.get('max_tracking_error'), k)} "
            f"| {_percent(m.get('saturation_fraction'))} "
            f"| {_percent(m.get('supervisor_active_fraction'))} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    """``rhonn-summarize DIR... [--unit U] [--out FILE [--overwrite]]`` (``argv``: default
    ``sys.argv[1:]``); a missing input or an occupied output: one line, exit status 2."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path)
    parser.add_argument("--unit", choices=sorted(SCALES), default=None)
    parser.add_argument("--out", type=Path, default=None, help="write the table to this file")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing --out")
    args = parser.parse_args(argv)
    try:
        if args.out is not None and args.out.exists() and not args.overwrite:
            raise SummaryError(f"--out {str(args.out)!r} exists; choose another or --overwrite")
        found = rows(args.dirs)
        if not found:
            raise SummaryError(f"no metrics.json under {', '.join(map(str, args.dirs))}")
        text = table(found, args.unit)
    except SummaryError as exc:
        print(f"error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
    if args.out is None:
        print(text, end="")
    else:
        write_text(args.out, text)
        print(args.out)
    unreadable = sum(m["status"] == "unreadable" for _, m in found)
    if unreadable:
        print(f"error: {unreadable} metrics.json unreadable (named above)", file=sys.stderr)
        raise SystemExit(2)


if __name__ == "__main__":
    main()
