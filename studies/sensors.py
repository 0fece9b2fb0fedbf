"""Study: what a real sensor costs (docs/results/sensors.md).

Claim: delay and a good encoder cost little; noise and coarse quantization are what hurt
the fast observers (``heli_rho3`` on the nominal rig, ``heli_course``; the arm's
``paper_sim1``), and the slower ``heli_rho3_noisy`` trades gust rejection for noise
tolerance on the three rigs. The suite's delay buffer and MuJoCo's native sensor delay
give the same numbers. 34 runs, seed 0 (the noise and the turbulence are seeded),
recording off; deterministic (``tests/test_studies.py`` re-runs a subset of them).

    python -m studies.sensors              # writes results/sensors.json
"""

from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):  # python studies/sensors.py
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from studies import _experiments

NAME = "sensors"
COMMON = ["recording=off"]
#: (row label, sensor overrides): the rows of the sensor table, in order
SENSORS = [
    ("ideal", ["sensor=ideal"]),
    ("`encoder` preset", ["sensor=encoder"]),
    ("quantization 2 pi / 16384", ["sensor.quantization=0.00038349519697141029"]),
    ("quantization 2 pi / 1024", ["sensor.quantization=0.0061359231515425647"]),
    ("noise 0.5 mrad", ["sensor.noise_std=0.0005"]),
    ("noise 5 mrad", ["sensor.noise_std=0.005"]),
    ("delay 1 ms, suite", ["sensor.delay=0.001", "sensor.delay_mode=suite"]),
    ("delay 1 ms, mujoco", ["sensor.delay=0.001", "sensor.delay_mode=mujoco"]),
    ("delay 5 ms, suite", ["sensor.delay=0.005", "sensor.delay_mode=suite"]),
    ("delay 5 ms, mujoco", ["sensor.delay=0.005", "sensor.delay_mode=mujoco"]),
    ("`cheap` preset", ["sensor=cheap"]),
]
EXPERIMENTS = {"rig": ["experiment=heli_course"], "arm": ["experiment=paper_sim1"]}
PLANTS = {"heli_yaw_light": "light", "heli_yaw": "nominal", "heli_yaw_heavy": "heavy"}
#: (row label, overrides) of the noisy-preset table (heli_course on the three rigs)
NOISY = [
    ("`heli_rho3`, ideal sensor", ["controller=heli_rho3", "sensor=ideal"]),
    ("`heli_rho3`, `sensor=cheap`", ["controller=heli_rho3", "sensor=cheap"]),
    ("`heli_rho3_noisy`, `sensor=cheap`", ["controller=heli_rho3_noisy", "sensor=cheap"]),
    ("`heli_rho3_noisy`, ideal sensor", ["controller=heli_rho3_noisy", "sensor=ideal"]),
]
RUNS = [
    (f"{where} | {label}", [*EXPERIMENTS[where], *overrides])
    for label, overrides in SENSORS
    for where in EXPERIMENTS
] + [
    (f"noisy | {label} | {plant}", ["experiment=heli_course", *overrides, f"plant={plant}"])
    for label, overrides in NOISY
    for plant in PLANTS
]
#: the runs the smoke check repeats (tests/test_studies.py)
SMOKE = ["rig | `encoder` preset", "arm | noise 5 mrad", "rig | delay 5 ms, mujoco"]


def run(labels: list[str] | None = None, extra: list[str] = ()) -> list[dict]:
    """The study's runs (all, or those of ``labels``), ``extra`` overrides added."""
    return _experiments.run(RUNS, COMMON, labels, extra)


def main() -> int:
    return _experiments.main(NAME, __doc__, __file__, RUNS, COMMON)


if __name__ == "__main__":
    sys.exit(main())
