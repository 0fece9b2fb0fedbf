"""Study: one controller setting per relative degree on the three yaw rigs (docs/results/rig.md).

Claim: on ``heli_course`` (errors from t = 3 s), one setting per relative degree, never
retuned, holds the heading within issue 3's target on the light, nominal and heavy
rigs: ``heli_rho3`` (the tail lag kept, relative degree 3) and ``heli_rho2`` (the lag
ignored, relative degree 2). Six runs, ideal sensor, seed 0 (the turbulence is seeded),
recording off; deterministic (``tests/test_studies.py`` re-runs them).

    python -m studies.rig_presets          # writes results/rig_presets.json
"""

from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):  # python studies/rig_presets.py
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from studies import _experiments

NAME = "rig_presets"
COMMON = ["experiment=heli_course", "recording=off"]
PLANTS = {"heli_yaw_light": "light", "heli_yaw": "nominal", "heli_yaw_heavy": "heavy"}
#: (label, overrides): the rows of the table, in order
RUNS = [(f"rho3, {plant}", [f"plant={plant}"]) for plant in PLANTS] + [
    (f"rho2, {plant}", ["controller=heli_rho2", "plant.relative_degree=2", f"plant={plant}"])
    for plant in PLANTS
]


def run(labels: list[str] | None = None, extra: list[str] = ()) -> list[dict]:
    """The study's runs (all, or those of ``labels``), ``extra`` overrides added."""
    return _experiments.run(RUNS, COMMON, labels, extra)


def main() -> int:
    return _experiments.main(NAME, __doc__, __file__, RUNS, COMMON)


if __name__ == "__main__":
    sys.exit(main())
