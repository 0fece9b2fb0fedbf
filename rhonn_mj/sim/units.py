"""The unit of the output, and the units it is shown in.

A plant's output is the position of its actuated joint, in the joint's unit: ``rad``
for a hinge, ``m`` for a slide (:attr:`rhonn_mj.plant.mujoco_plant.MujocoPlant.unit`).
Errors and their metrics carry that unit; tables and figures may show them in a scaled
unit of the same quantity (mrad, deg; mm, um). Plain Python, no simulator.
"""

from __future__ import annotations

import math

__all__ = ["SCALES", "BASE_UNITS", "scale", "shown_unit", "derivative_units"]

#: shown unit -> (the base unit it scales, the factor from the base).
SCALES = {
    "rad": ("rad", 1.0),
    "mrad": ("rad", 1e3),
    "deg": ("rad", 180.0 / math.pi),
    "m": ("m", 1.0),
    "mm": ("m", 1e3),
    "um": ("m", 1e6),
}

#: The base units a plant's output can have.
BASE_UNITS = ("rad", "m")

#: The unit a table shows a base unit in unless told otherwise.
_DEFAULT_SHOWN = {"rad": "mrad", "m": "mm"}


def scale(unit: str, shown: str) -> float:
    """The factor from ``unit`` (a base unit) to ``shown``; ValueError if ``shown`` is not
    a unit of the same quantity (a run in m shown in deg)."""
    if shown not in SCALES:
        raise ValueError(f"unit {shown!r} is not one of {sorted(SCALES)}")
    base, factor = SCALES[shown]
    if unit != base:
        same = sorted(u for u, (b, _) in SCALES.items() if b == unit)
        raise ValueError(
            f"a run in {unit or 'an unknown unit'!r} cannot be shown in {shown!r}"
            + (f" (use one of {same})" if same else "")
        )
    return factor


def shown_unit(unit: str, shown: str | None = None) -> str:
    """``shown`` if given, else the table default for ``unit`` (mrad for rad, mm for m)."""
    return shown if shown is not None else _DEFAULT_SHOWN.get(unit, unit)


def derivative_units(unit: str, n: int) -> list[str]:
    """The units of ``[x, x', x'', ...][:n]`` for an output in ``unit``."""
    return [unit if k == 0 else f"{unit}/s" if k == 1 else f"{unit}/s^{k}" for k in range(n)]
