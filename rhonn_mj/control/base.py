"""What every controller shares: the input limits, the saturation, the signals' first columns.

Each controller kind has a config schema (a dataclass derived from
:class:`ControllerConfig`, stored in Hydra's ConfigStore by
:func:`rhonn_mj.config.register_configs`) whose defaults are the tuned values for the
paper's arm; the YAML presets in ``conf/controller/`` state only what differs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from rhonn_mj.control.normal_form import (
    check_hurwitz,
    control_gain_at,
    observer_gain_at,
    observer_matrix,
    tracking_error_matrix,
)

__all__ = [
    "ControllerConfig",
    "PoleGainsConfig",
    "ControllerBase",
    "input_limits",
    "check_positive",
    "check_nonneg",
    "gain_vector",
    "observer_gain",
    "control_gain",
    "gain_settings",
]


@dataclass
class ControllerConfig:
    """Settings every controller kind has.

    ``kind`` picks the controller (:mod:`rhonn_mj.control.registry`); ``u_min``/``u_max``
    are the input limits, null for the actuator's ``ctrlrange``.
    """

    kind: str = "rhonn"
    u_min: float | None = None
    u_max: float | None = None


@dataclass
class PoleGainsConfig(ControllerConfig):
    """The gains of a controller built on the observer (15) and the law (25).

    ``observer_gain`` is K_o of eq. (15), ``control_gain`` K_c of eq. (25) (``K_c[i]``
    multiplies the i-th derivative of the error); the defaults are the arm's: observer
    poles at -200, double, error poles at -50, double. ``observer_bandwidth`` /
    ``controller_bandwidth``, when set, place every observer / tracking-error pole at
    minus that value instead (Gao's bandwidth parameterization, :func:`observer_gain`,
    :func:`control_gain`): two scalars a tuner can search.
    """

    observer_gain: list[float] = field(default_factory=lambda: [400.0, 4.0e4])
    control_gain: list[float] = field(default_factory=lambda: [2500.0, 100.0])
    observer_bandwidth: float | None = None
    controller_bandwidth: float | None = None


def input_limits(config: ControllerConfig, u_limits: tuple[float, float]) -> tuple[float, float]:
    """The controller's input range: its own ``u_min``/``u_max``, else the actuator's."""
    u_min = u_limits[0] if config.u_min is None else config.u_min
    u_max = u_limits[1] if config.u_max is None else config.u_max
    if not u_min < u_max:
        raise ValueError(f"controller.u_min must be < controller.u_max, got {u_min}, {u_max}")
    return float(u_min), float(u_max)


def check_positive(value: float, setting: str) -> float:
    """``value`` as a float, or ValueError naming ``setting`` unless finite and > 0."""
    number = isinstance(value, int | float) and not isinstance(value, bool)
    if not (number and np.isfinite(value) and value > 0):
        raise ValueError(f"{setting} must be a finite number > 0, got {value!r}")
    return float(value)


def check_nonneg(value: float, setting: str) -> float:
    """``value`` as a float, or ValueError naming ``setting`` unless finite and >= 0."""
    number = isinstance(value, int | float) and not isinstance(value, bool)
    if not (number and np.isfinite(value) and value >= 0):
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


def observer_gain(config, rho: int) -> np.ndarray:
    """K_o of eq. (15): ``config.observer_gain`` checked (rho finite entries, A - K_o C^T
    Hurwitz; the errors name ``controller.observer_gain``), or, if the config has an
    ``observer_bandwidth`` that is set, every observer pole at ``-observer_bandwidth``
    (:func:`~rhonn_mj.control.normal_form.observer_gain_at`; the setting wins over
    ``observer_gain``)."""
    bandwidth = getattr(config, "observer_bandwidth", None)
    if bandwidth is not None:
        return observer_gain_at(rho, check_positive(bandwidth, "controller.observer_bandwidth"))
    k = gain_vector(config.observer_gain, rho, "controller.observer_gain")
    check_hurwitz(observer_matrix(k), setting="controller.observer_gain")
    return k


def control_gain(config, rho: int) -> np.ndarray:
    """K_c of eq. (25): ``config.control_gain`` checked (rho finite entries, the tracking
    error's companion matrix Hurwitz; the errors name ``controller.control_gain``), or,
    if the config has a ``controller_bandwidth`` that is set, every tracking-error pole
    at ``-controller_bandwidth`` (:func:`~rhonn_mj.control.normal_form.control_gain_at`;
    the setting wins over ``control_gain``)."""
    bandwidth = getattr(config, "controller_bandwidth", None)
    if bandwidth is not None:
        w = check_positive(bandwidth, "controller.controller_bandwidth")
        return control_gain_at(rho, w)
    k = gain_vector(config.control_gain, rho, "controller.control_gain")
    check_hurwitz(tracking_error_matrix(k), setting="controller.control_gain")
    return k


def gain_settings(config) -> tuple[str, str]:
    """The settings that hold the observer's and the controller's gains, as errors name
    them: ``controller.observer_bandwidth`` where it is set, else
    ``controller.observer_gain`` (likewise for the control gain)."""
    obs = "observer_bandwidth" if getattr(config, "observer_bandwidth", None) else "observer_gain"
    ctl = (
        "controller_bandwidth" if getattr(config, "controller_bandwidth", None) else "control_gain"
    )
    return f"controller.{obs}", f"controller.{ctl}"


class ControllerBase:
    """What every controller class shares: the checks of the loop's arguments, the
    output buffers, and ``step`` around a compiled kernel.

    A subclass sets ``kind``, ``Config``, ``needs_truth`` and ``nominal_gain`` (the
    setting holding its prior of the input gain g, or None), calls
    :meth:`_init_common` and :meth:`_init_outputs` in its constructor, and implements
    :meth:`_kernel`, one compiled step of every row.
    """

    kind: ClassVar[str]
    Config: ClassVar[type]
    needs_truth: ClassVar[bool] = False
    nominal_gain: ClassVar[str | None] = None

    def _init_common(self, config, relative_degree: int, dt: float, nsim: int) -> int:
        """Check and keep the arguments every controller takes; return rho."""
        rho = int(relative_degree)
        if rho < 1:
            raise ValueError(f"plant.relative_degree must be >= 1, got {relative_degree}")
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"sim.control_period must be > 0, got {dt}")
        if nsim < 1:
            raise ValueError(f"nsim must be >= 1, got {nsim}")
        self.config = config
        self.rho = rho
        self.dt = float(dt)
        self.nsim = int(nsim)
        return rho

    def _init_outputs(self, signals) -> None:
        """The signal list and the buffers: ``outputs`` (nsim, len(signals)), the input."""
        self.signals = tuple(signals)
        self.outputs = np.zeros((self.nsim, len(self.signals)))
        self._y = np.zeros(self.nsim)

    def _kernel(self, y: np.ndarray, reference: np.ndarray) -> bool:
        """One step of every row; False if anything went non-finite."""
        raise NotImplementedError

    def kernel_args(self):
        """The compiled step for a compiled loop, or None if this controller has none.

        Returns ``(kernel, args)``: ``kernel`` a numba-compiled function of module scope,
        ``kernel(y, ref, args, lo, hi) -> bool``, that does what :meth:`step` does for
        rows ``lo:hi`` only (reading ``y[lo:hi]`` and ``ref`` of shape (1, rho + 1),
        writing rows ``lo:hi`` of :attr:`outputs`; False if anything went non-finite),
        and ``args`` the tuple of this controller's live arrays it works on (the state,
        the parameters, :attr:`outputs`), so that a loop calling it leaves the
        controller exactly as :meth:`step` would. A compiled loop
        (:mod:`rhonn_mj.sim.compiled_loop`) runs the whole closed loop around it.
        """
        return None

    def step(self, t: float, y: np.ndarray | float, reference: np.ndarray) -> np.ndarray:
        """Advance one control period and return the control to hold over it.

        Parameters
        ----------
        t : float
            Time [s].
        y : float or (nsim,)
            Sensed output.
        reference : (rho + 1,) or (nsim, rho + 1)
            ``[y_d, y_d', ..., y_d^(rho)]`` at time t.

        Returns
        -------
        u : (nsim,) applied control (a view of :attr:`outputs`; copy to keep it).

        Raises
        ------
        FloatingPointError
            If the controller's state or the control became non-finite.
        """
        self._y[:] = y
        ref = reference if reference.ndim == 2 else reference[None, :]
        if not self._kernel(self._y, ref):
            raise FloatingPointError(f"controller state became non-finite at t = {t:.6g} s")
        return self.outputs[:, 0]
