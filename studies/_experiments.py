"""Running a study's experiments through the public API and writing its results file."""

from __future__ import annotations

import time
from collections.abc import Sequence

from studies import _results

#: the metrics kept of every run (those of metrics.json, SI units: rad, rad/s, fractions)
KEEP = (
    "status",
    "diverged_at",
    "controller",
    "t_start",
    "rms_tracking_error",
    "max_tracking_error",
    "rms_observer_error",
    "saturation_fraction",
    "supervisor_active_fraction",
    "control_steps",
)


def run_one(overrides: Sequence[str]) -> dict:
    """The kept metrics and the settings a table names of one run (``rhonn_mj.evaluate``)."""
    import rhonn_mj

    cfg = rhonn_mj.compose(list(overrides))
    _, metrics = rhonn_mj.evaluate(cfg)
    return {
        "seed": cfg.seed,
        "sim_duration_s": cfg.sim.duration,
        "control_period_s": cfg.sim.control_period,
        "supervisor": bool(getattr(cfg.controller.supervisor, "enabled", False)),
        "disturbance": cfg.disturbance.kind,
        "disturbance_amplitude": cfg.disturbance.amplitude,
        "disturbance_frequency_hz": cfg.disturbance.frequency,
        "metrics": {key: metrics[key] for key in KEEP},
    }


def run(
    runs: Sequence[tuple[str, Sequence[str]]],
    common: Sequence[str],
    labels: Sequence[str] | None = None,
    extra: Sequence[str] = (),
) -> list[dict]:
    """The runs (all, or those of ``labels``); ``extra`` overrides are added to each run
    but not recorded (the smoke test uses them to show that a change is caught)."""
    out = []
    for label, overrides in runs:
        if labels is None or label in labels:
            result = run_one([*common, *overrides, *extra])
            out.append({"label": label, "overrides": [*common, *overrides], **result})
    return out


def main(name: str, doc: str, study_file: str, runs, common) -> int:
    """Run a study and write ``results/<name>.json`` with its provenance."""
    start = time.perf_counter()
    done = run(runs, common)
    wall = time.perf_counter() - start
    path = _results.write(
        name,
        {
            "claim": doc.split("\n\n")[1].replace("\n", " "),
            "command": f"python -m studies.{name}",
            "provenance": _results.provenance(study_file, wall_s=wall),
            "runs": done,
        },
    )
    print(f"wrote {path.relative_to(_results.ROOT)} ({len(done)} runs, {wall:.1f} s)")
    return 0
