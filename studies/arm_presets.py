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
from pathlib import Path

if __package__ in (None, ""):  # python studies/arm_presets.py
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from studies import _experiments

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


def run(labels: list[str] | None = None, extra: list[str] = ()) -> list[dict]:
    """The study's runs (all, or those of ``labels``), ``extra`` overrides added."""
    return _experiments.run(RUNS, COMMON, labels, extra)


def main() -> int:
    return _experiments.main(NAME, __doc__, __file__, RUNS, COMMON)


if __name__ == "__main__":
    sys.exit(main())
