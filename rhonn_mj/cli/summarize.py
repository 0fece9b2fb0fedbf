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
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import yaml

from rhonn_mj.sim.units import SCALES, scale, shown_unit


def rows(paths: list[Path]) -> list[tuple[str, dict]]:
    """(label, metrics) of every run under ``paths``; an unreadable metrics.json is a
    row with status ``unreadable`` (and the reason on stderr), not a crash."""
    found = []
    for path in paths:
        if not path.exists():
            raise SystemExit(f"error: {path}: no such directory")
        for metrics in sorted(path.rglob("metrics.json")):
            overrides_file = metrics.parent / ".hydra" / "overrides.yaml"
            overrides = (
                yaml.safe_load(overrides_file.read_text())
                if overrides_file.exists()
                else [metrics.parent.name]
            )
            label = " ".join(o for o in overrides if not o.startswith(("recording", "hydra")))
            try:
                found.append((label, json.loads(metrics.read_text())))
            except (OSError, ValueError) as exc:
                print(f"warning: {metrics}: unreadable ({exc})", file=sys.stderr)
                found.append((label, {"status": "unreadable"}))
    return found


def _scaled(value, k: float) -> str:
    return "-" if value is None else f"{value * k:.3g}"


def _percent(value) -> str:
    return "-" if value is None else f"{value:.2%}"


def main(argv: list[str] | None = None) -> None:
    """``rhonn-summarize DIR... [--unit U]`` (``argv``: default ``sys.argv[1:]``)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path)
    parser.add_argument("--unit", choices=sorted(SCALES), default=None)
    args = parser.parse_args(argv)
    found = rows(args.dirs)
    if not found:
        raise SystemExit(f"error: no metrics.json under {', '.join(map(str, args.dirs))}")
    units = {m.get("unit") or "rad" for _, m in found if "rms_tracking_error" in m}
    if len(units) > 1:
        raise SystemExit(f"error: the runs are in different units {sorted(units)}; one table each")
    shown = shown_unit(next(iter(units), "rad"), args.unit)
    try:
        factors = {u: scale(u, shown) for u in units}
    except ValueError as exc:  # runs in m and in rad, or --unit deg for runs in m
        raise SystemExit(f"error: --unit: {exc}") from None
    print(
        f"| run | controller | status | RMS error [{shown}] | max error [{shown}] "
        "| saturated | supervisor active |"
    )
    print("|---|---|---|---|---|---|---|")
    for label, m in found:
        k = factors.get(m.get("unit") or "rad", 1.0)
        status = m["status"] + (", POOR" if m.get("tracking") == "poor" else "")
        print(
            f"| {label} | {m.get('controller', 'rhonn')} | {status} "
            f"| {_scaled(m.get('rms_tracking_error'), k)} "
            f"| {_scaled(m.get('max_tracking_error'), k)} "
            f"| {_percent(m.get('saturation_fraction'))} "
            f"| {_percent(m.get('supervisor_active_fraction'))} |"
        )


if __name__ == "__main__":
    main()
