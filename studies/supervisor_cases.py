"""Study: what each of the supervisor's choices does under a poor initial g (docs/results/arm.md).

Claim: on ``supervisor_poor_init`` (the disturbed arm, the initial g estimate 15 times
the true g), over the whole run from t = 0, the shipped supervisor (model-free error,
Q1 = diag(K_c[0], 1), boundary layer, output norm) keeps the error inside M_e; without
it, or with the paper's own choices (the RHONN observer's error, Q1 = I), the error is
larger or the torque saturates. Seven runs, ideal sensor, seed 0, recording off;
deterministic (``tests/test_studies.py`` re-runs two of them).

    python -m studies.supervisor_cases     # writes results/supervisor_cases.json
"""

from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):  # python studies/supervisor_cases.py
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from studies import _experiments

NAME = "supervisor_cases"
COMMON = ["experiment=supervisor_poor_init", "metrics.t_start=0", "recording=off"]
#: (label, description, overrides): the rows of the table, in order
CASES = [
    (
        "as shipped",
        "as shipped (model-free e, Q1 = diag(K_c[0], 1), boundary layer, output norm)",
        [],
    ),
    ("none", "none", ["controller.supervisor.enabled=false"]),
    (
        "estimate=rhonn",
        "e from the RHONN observer",
        ["controller.supervisor.estimate=rhonn"],
    ),
    ("q1=I", "Q1 = I", ["controller.supervisor.q1=[1.0,1.0]"]),
    (
        "both",
        "both",
        ["controller.supervisor.estimate=rhonn", "controller.supervisor.q1=[1.0,1.0]"],
    ),
    ("pure sgn", "pure sgn", ["controller.supervisor.boundary_layer=0"]),
    ("norm=full", "the paper's full-vector norm", ["controller.supervisor.norm=full"]),
]
RUNS = [(label, overrides) for label, _, overrides in CASES]
DESCRIPTION = {label: text for label, text, _ in CASES}


def run(labels: list[str] | None = None, extra: list[str] = ()) -> list[dict]:
    """The study's runs (all, or those of ``labels``), ``extra`` overrides added."""
    return _experiments.run(RUNS, COMMON, labels, extra)


def main() -> int:
    return _experiments.main(NAME, __doc__, __file__, RUNS, COMMON)


if __name__ == "__main__":
    sys.exit(main())
