"""Study: the arm's presets at the paper's horizon (README headline table, docs/results/arm.md).

Claim: on the paper's single-link arm (``y_d = sin t``, 20 s, 1 ms control period,
errors over t >= 5 s on the true joint angle) the tuned RHONN presets track within
issue 2's targets, the printed gains (``paper_literal``) do not, and the supervisor
bounds the error of a poorly initialized controller. Six runs, ideal sensor, seed 0,
recording off; deterministic (the compiled loop, no noise), so a re-run gives the same
numbers bit for bit (``tests/test_studies.py`` checks it).

    python -m studies.arm_presets        # writes results/arm_presets.json (about 30 s cold)
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

if __package__ in (None, ""):  # python studies/arm_presets.py
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from studies import _results

NAME = "arm_presets"
COMMON = ["recording=off"]
#: (label, overrides): the rows of the table, in order
RUNS = [
    ("paper_sim1", ["experiment=paper_sim1"]),
    ("paper_sim1_disturbed", ["experiment=paper_sim1_disturbed"]),
    ("paper_sim2", ["experiment=paper_sim2"]),
    ("paper_literal", ["experiment=paper_literal"]),
    ("supervisor_poor_init", ["experiment=supervisor_poor_init"]),
    (
        "supervisor_poor_init, supervisor off",
        ["experiment=supervisor_poor_init", "controller.supervisor.enabled=false"],
    ),
]
#: the metrics kept (those of metrics.json, SI units: rad, rad/s, fractions)
KEEP = (
    "status",
    "controller",
    "t_start",
    "rms_tracking_error",
    "max_tracking_error",
    "rms_observer_error",
    "saturation_fraction",
    "supervisor_active_fraction",
    "control_steps",
)


def run_one(overrides: list[str]) -> dict:
    """The kept metrics of one run (``rhonn_mj.evaluate``)."""
    import rhonn_mj

    cfg = rhonn_mj.compose([*COMMON, *overrides])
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


def run(labels: list[str] | None = None, extra: list[str] = ()) -> list[dict]:
    """The study's runs (all, or those of ``labels``); ``extra`` overrides are added to
    each run but not recorded (the smoke test uses them to show a change is caught)."""
    out = []
    for label, overrides in RUNS:
        if labels is None or label in labels:
            result = run_one([*overrides, *extra])
            out.append({"label": label, "overrides": [*overrides, *COMMON], **result})
    return out


def main() -> int:
    start = time.perf_counter()
    runs = run()
    wall = time.perf_counter() - start
    path = _results.write(
        NAME,
        {
            "claim": __doc__.split("\n\n")[1].replace("\n", " "),
            "command": f"python -m studies.{NAME}",
            "provenance": _results.provenance(__file__, wall_s=wall),
            "runs": runs,
        },
    )
    print(f"wrote {path.relative_to(_results.ROOT)} ({len(runs)} runs, {wall:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
