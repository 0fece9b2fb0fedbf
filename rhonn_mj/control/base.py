"""What every controller shares: the input limits, the saturation, the signals' first columns.

Each controller kind has a config schema (a dataclass derived from
:class:`ControllerConfig`, stored in Hydra's ConfigStore by
:func:`rhonn_mj.config.register_configs`) whose defaults are the tuned values for the
paper's arm; the YAML presets in ``conf/controller/`` state only what differs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ControllerConfig", "input_limits", "check_positive", "check_nonneg", "gain_vector"]


@dataclass
class ControllerConfig:
    """Settings every controller kind has.

    ``kind`` picks the controller (:mod:`rhonn_mj.control.registry`); ``u_min``/``u_max``
    are the input limits, null for the actuator's ``ctrlrange``.
    """

    kind: str = "rhonn"
    u_min: float | None = None
    u_max: float | None = None


def input_limits(config: ControllerConfig, u_limits: tuple[float, float]) -> tuple[float, float]:
    """The controller's input range: its own ``u_min``/``u_max``, else the actuator's."""
    u_min = u_limits[0] if config.u_min is None else config.u_min
    u_max = u_limits[1] if config.u_max is None else config.u_max
    if not u_min < u_max:
        raise ValueError(f"controller.u_min must be < controller.u_max, got {u_min}, {u_max}")
    return float(u_min), float(u_max)


def check_positive(value: float, setting: str) -> float:
    """``value`` as a float, or ValueError naming ``setting`` unless finite and > 0."""
    if not (isinstance(value, int | float) and np.isfinite(value) and value > 0):
        raise ValueError(f"{setting} must be a finite number > 0, got {value!r}")
    return float(value)


def check_nonneg(value: float, setting: str) -> float:
    """``value`` as a float, or ValueError naming ``setting`` unless finite and >= 0."""
    if not (isinstance(value, int | float) and np.isfinite(value) and value >= 0):
        raise ValueError(f"{setting} must be a finite number >= 0, got {value!r}")
    return float(value)


def gain_vector(values, rho: int, setting: str) -> np.ndarray:
    """A gain vector of length ``rho`` (one entry per normal-form state), finite."""
    try:
        gain = np.asarray(list(values), dtype=float)
    except (TypeError, ValueError):
        gain = np.zeros(0)
    if gain.shape != (rho,) or not np.all(np.isfinite(gain)):
        raise ValueError(
            f"{setting} must be a list of {rho} finite numbers (one per normal-form state, "
            f"relative degree {rho}), got {values!r}"
        )
    return gain
