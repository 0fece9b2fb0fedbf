"""Checks of a whole run's settings that no single builder can make, before any step.

- every number anywhere in the config is finite (NaN or inf in a reference, a
  supervisor or a network setting would otherwise start the run and show up as a plant
  divergence at t = 0), with its dotted name;
- seeds are >= 0 (numpy's generators take no negative seed);
- a setting the run does not use is an error, not ignored: a reference or disturbance
  field that its ``kind`` does not read, set away from its default;
- the sensor delay is shorter than the horizon, the divergence bound is > 0;
- a dead zone sized from the sensor (``controller.robust.dead_zone_margin``) is sized
  from the run's sensor: ``controller.robust.sensor_quantization`` / ``sensor_noise_std``
  equal ``sensor.quantization`` / ``sensor.noise_std`` (the rig presets interpolate
  them; a preset that sets the margin without them would size a dead zone of 0);
- the memory the record of the horizon needs is estimated before it is allocated.
"""

from __future__ import annotations

import math
import os
from dataclasses import fields, is_dataclass
from typing import Any

__all__ = ["check_config", "check_memory"]

#: reference.kind / disturbance.kind -> the fields that kind reads (besides ``kind``).
REFERENCE_FIELDS = {
    "sine": {"amplitude", "frequency", "phase", "offset"},
    "multisine": {"components", "offset"},
    "steps": {"initial", "steps", "offset"},
}
DISTURBANCE_FIELDS = {
    "none": set(),
    "sine": {"amplitude", "frequency", "phase", "offset", "t_start"},
    "step": {"amplitude", "t_start", "offset"},
    "gust": {
        "offset",
        "amplitude",
        "gust_duration",
        "gust_period",
        "t_start",
        "turbulence_std",
        "turbulence_tau",
    },
}


def _numbers(node: Any, prefix: str):
    """(dotted name, value) of every int or float in a dataclass/list tree."""
    if is_dataclass(node):
        for f in fields(node):
            yield from _numbers(getattr(node, f.name), f"{prefix}.{f.name}" if prefix else f.name)
    elif isinstance(node, list | tuple):
        for i, item in enumerate(node):
            yield from _numbers(item, f"{prefix}[{i}]")
    elif isinstance(node, dict):
        for key, item in node.items():
            yield from _numbers(item, f"{prefix}.{key}")
    elif isinstance(node, int | float) and not isinstance(node, bool):
        yield prefix, node


def _unused(config: Any, used: set[str], group: str) -> None:
    kind = config.kind
    default = type(config)()
    for f in fields(config):
        if f.name in used or f.name in ("kind", "name"):
            continue
        if getattr(config, f.name) != getattr(default, f.name):
            raise ValueError(
                f"{group}.{f.name} is set, but {group}.kind={kind} does not use it "
                f"(it reads {', '.join(sorted(used)) or 'nothing'}); remove it or pick the "
                "kind that uses it"
            )


def check_config(c: Any) -> None:
    """Raise ValueError naming the setting for any of the module docstring's cases."""
    for name, value in _numbers(c, ""):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be a finite number, got {value}")
    for name in ("seed", "fleet.seed"):
        value = c.seed if name == "seed" else c.fleet.seed
        if value < 0:
            raise ValueError(f"{name} must be >= 0 (a numpy random seed), got {value}")
    for group, table in (("reference", REFERENCE_FIELDS), ("disturbance", DISTURBANCE_FIELDS)):
        config = getattr(c, group)
        if config.kind in table:  # an unknown kind is the builder's error, with the list
            _unused(config, table[config.kind], group)
    if not c.sim.duration > 0:  # before the checks that compare other settings with it
        raise ValueError(f"sim.duration must be > 0 [s], got {c.sim.duration}")
    if not c.sensor.delay < c.sim.duration:
        raise ValueError(
            f"sensor.delay ({c.sensor.delay} s) must be shorter than the horizon "
            f"sim.duration ({c.sim.duration} s)"
        )
    _check_sensor_sizing(c)
    if not c.metrics.divergence_bound > 0:
        raise ValueError(
            f"metrics.divergence_bound must be > 0 (in the output's unit), got "
            f"{c.metrics.divergence_bound}"
        )


def _check_sensor_sizing(c: Any) -> None:
    rob = getattr(c.controller, "robust", None)
    if rob is None or getattr(rob, "dead_zone_margin", None) is None:
        return
    told = (rob.sensor_quantization, rob.sensor_noise_std)
    if told != (c.sensor.quantization, c.sensor.noise_std):
        raise ValueError(
            "controller.robust.dead_zone_margin sizes the dead zone from "
            f"controller.robust.sensor_quantization / sensor_noise_std = {told[0]} / "
            f"{told[1]}, not the run's sensor.quantization / sensor.noise_std = "
            f"{c.sensor.quantization} / {c.sensor.noise_std}: set them to "
            "${sensor.quantization} and ${sensor.noise_std}"
        )


def check_memory(steps: int, columns: int, setting: str = "sim.duration") -> None:
    """ValueError naming ``setting`` if a record of ``steps`` rows of ``columns`` float64
    columns (twice: the loop's arrays and the saved copy) needs more than half the memory
    available."""
    need = 2 * 8 * steps * columns
    try:
        available = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError):  # not on this platform: do not guess
        return
    if need > available / 2:
        raise ValueError(
            f"{setting}: the record of {steps} control steps needs about {need / 2**30:.3g} GiB, "
            f"more than half the {available / 2**30:.3g} GiB available; shorten the horizon or "
            "lengthen sim.control_period"
        )
