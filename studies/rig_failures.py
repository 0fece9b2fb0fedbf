"""Study: the settings of ``heli_rho3`` that do not work on the rig (docs/results/rig.md).

Claim: on ``heli_course`` the richer network and the adaptation of g do as well or better
with an ideal sensor but drift or diverge under the encoder's quantization; a g estimate
far above the heavy rig's g slows it until it saturates; the supervisor with its
defaults, on the light rig, bangs the thrust at the seeds whose start transient crosses
its band. Nine runs, recording off; deterministic per seed (``tests/test_studies.py``
re-runs a subset).

    python -m studies.rig_failures         # writes results/rig_failures.json
"""

from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):  # python studies/rig_failures.py
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from studies import _experiments

NAME = "rig_failures"
COMMON = ["experiment=heli_course", "recording=off"]
#: (label, what it shows, overrides): the rows of the table, in order
CASES = [
    (
        "order-2 network",
        "the order-2 network",
        [
            "plant=heli_yaw",
            "sensor=encoder",
            "controller.rhonn.terms=null",
            "controller.rhonn.beta=0.1",
        ],
    ),
    (
        "order-2 network, beta 2",
        "the order-2 network, steeper sigmoids",
        [
            "plant=heli_yaw",
            "sensor=encoder",
            "controller.rhonn.terms=null",
            "controller.rhonn.beta=2.0",
        ],
    ),
    (
        "adapting g, encoder",
        "adapting g",
        ["plant=heli_yaw", "sensor=encoder", "controller.gamma2=1e6"],
    ),
    ("adapting g, ideal", "adapting g, ideal sensor", ["plant=heli_yaw", "controller.gamma2=1e6"]),
    (
        "heavy, g_init 55",
        "g_hat far above the heavy rig's g",
        ["plant=heli_yaw_heavy", "controller.g_init=55"],
    ),
] + [
    (
        f"light, supervisor, seed {seed}",
        "the supervisor with its defaults",
        ["plant=heli_yaw_light", "controller.supervisor.enabled=true", f"seed={seed}"],
    )
    for seed in (0, 1, 2, 3)
]
RUNS = [(label, overrides) for label, _, overrides in CASES]
DESCRIPTION = {label: text for label, text, _ in CASES}
#: the runs the smoke check repeats (tests/test_studies.py)
SMOKE = ["order-2 network, beta 2", "light, supervisor, seed 1"]


def run(labels: list[str] | None = None, extra: list[str] = ()) -> list[dict]:
    """The study's runs (all, or those of ``labels``), ``extra`` overrides added."""
    return _experiments.run(RUNS, COMMON, labels, extra)


def main() -> int:
    return _experiments.main(NAME, __doc__, __file__, RUNS, COMMON)


if __name__ == "__main__":
    sys.exit(main())
