"""Baseline: high-gain observer + feedback linearization on a fixed nominal model.

The RHONN controller's law without the learning: the RHONN observer (eq. 15) and
control (eq. 25) with the network's estimates ``W1^T z`` and ``W2^T z`` replaced by
fixed nominal constants ``f0`` and ``g0``. One sampled-data step at control period
``dt``, given only the sensed output ``y`` and ``r = [y_d, y_d', ..., y_d^(rho)]``::

    e_hat  = x_d - x_hat,   x_d = r[:rho]
    u_main = (-f0 + y_d^(rho) + K_c^T e_hat) / g0                  # eq. (25), W^T z -> f0, g0
    u      = clip(u_main, u_min, u_max)                            # input limits
    y~     = y - C^T x_hat
    x_hat' = A x_hat + B (f0 + g0 u) + K_o y~                      # eq. (15), W^T z -> f0, g0

and ``x_hat`` advances by one forward-Euler step of length ``dt`` with u held (the
RHONN's integration, so that the two laws agree step for step: with the bias-only
regressor, ``gamma1 = gamma2 = 0`` and ``g_init = g0`` the RHONN controller computes
exactly this). The observer is driven by the applied (saturated) control.

``f0`` defaults to 0: a model-free user knows no f; ``g0 > 0`` is the nominal input
gain (on the arm the known lower bound g_L = 2, as the RHONN's ``g_init``). With
``f0 = 0`` the observer is the classic high-gain observer of a chain of integrators
(Khalil), plus the nominal input path ``g0 u``; everything it does not know (f, the
error in g0, the disturbance) enters as an unmodelled input to the last state and
shows as a tracking error that falls with the observer and controller gains.

Controller state has a leading simulation axis, ``x_hat`` (nsim, rho), so the same
compiled step serves one plant or many in lockstep. Plain numpy + numba; no mujoco.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from rhonn_mj.control.base import (
    ControllerBase,
    PoleGainsConfig,
    check_positive,
    control_gain,
    gain_settings,
    input_limits,
    observer_gain,
)
from rhonn_mj.control.normal_form import check_sampled_loop
from rhonn_mj.sim.protocols import SATURATED, Signal, U, state_estimates

__all__ = ["HGOFLConfig", "HGOFLController"]


@dataclass
class HGOFLConfig(PoleGainsConfig):
    """Settings of :class:`HGOFLController`; the defaults are the arm's, the RHONN's poles.

    ``observer_gain`` is K_o of eq. (15) (arm: poles at -200, double, ``[400, 4e4]``),
    ``control_gain`` K_c of eq. (25) (``K_c[i]`` multiplies the i-th derivative of the
    error; arm: poles at -50, double, ``[2500, 100]``), both exactly the RHONN preset's
    of the same plant family. ``f0`` and ``g0`` are the fixed nominal model
    ``y^(rho) = f0 + g0 u`` (arm: f0 = 0, nothing known of f; g0 = 2, the known g_L, the
    RHONN's ``g_init``).
    The gain settings are :class:`~rhonn_mj.control.base.PoleGainsConfig`'s.
    """

    kind: str = "hgo_fl"
    f0: float = 0.0
    g0: float = 2.0


# Layout of the packed parameter vector handed to the compiled step.
_DT, _F0, _G0, _UMIN, _UMAX = range(5)
_NSCALAR = 5
# Columns of outputs before the state estimates: u, saturated, u_main.
_NHEAD = 3


@numba.njit(cache=True)
def _step(y, ref, xh_all, p, out):  # pragma: no cover - compiled
    """One control step for every simulation; returns False if anything went non-finite.

    y (nsim,), ref (1 or nsim, rho+1), xh_all (nsim, rho) observer state, p packed
    parameters ``[dt, f0, g0, u_min, u_max, K_o, K_c]``, out (nsim, 5 + rho): u,
    saturated, u_main, x_hat at the sampling instant (before this step's update), f0, g0.
    """
    rho = xh_all.shape[1]
    ko = p[_NSCALAR : _NSCALAR + rho]
    kc = p[_NSCALAR + rho : _NSCALAR + 2 * rho]
    dt, f0, g0 = p[_DT], p[_F0], p[_G0]
    finite = True
    for i in range(xh_all.shape[0]):
        r = ref[i] if ref.shape[0] > 1 else ref[0]
        xh = xh_all[i]
        o = out[i]
        for j in range(rho):
            o[_NHEAD + j] = xh[j]  # the estimate at t_k, before y_k updates it
        ke_hat = 0.0
        for j in range(rho):
            ke_hat += kc[j] * (r[j] - xh[j])
        u_main = (-f0 + r[rho] + ke_hat) / g0  # eq. (25) with W1^T z = f0, W2^T z = g0
        u = min(max(u_main, p[_UMIN]), p[_UMAX])
        # Observer (15) with the nominal model, forward Euler over one control period.
        y_err = y[i] - xh[0]
        xdot_last = f0 + g0 * u
        for j in range(rho - 1):
            xh[j] += dt * (xh[j + 1] + ko[j] * y_err)
        xh[rho - 1] += dt * (xdot_last + ko[rho - 1] * y_err)
        o[0] = u
        o[1] = 1.0 if u != u_main else 0.0
        o[2] = u_main
        o[_NHEAD + rho] = f0
        o[_NHEAD + rho + 1] = g0
        if not np.isfinite(u_main):
            finite = False
        for j in range(rho):
            if not np.isfinite(xh[j]):
                finite = False
    return finite


@numba.njit(cache=True)
def _step_rows(y, ref, args, lo, hi):  # pragma: no cover - compiled
    """:func:`_step` of rows ``lo:hi`` (the kernel of :meth:`HGOFLController.kernel_args`)."""
    xh_all, p, out = args
    return _step(y[lo:hi], ref, xh_all[lo:hi], p, out[lo:hi])


class HGOFLController(ControllerBase):
    """High-gain observer + feedback linearization on a fixed nominal model ``(f0, g0)``.

    Parameters
    ----------
    config : HGOFLConfig
    relative_degree : int
        rho, the length of the observer state; the gains must have this length.
    dt : float
        Control period [s]; the observer is integrated at this period.
    u_limits : (float, float)
        Input range used when ``config.u_min``/``u_max`` are unset.
    nsim : int
        Number of simulations driven in lockstep (leading axis of the state).

    Raises
    ------
    ValueError
        Naming the setting: rho < 1, gains of the wrong length, non-finite or not
        Hurwitz, an observer unstable when sampled at ``dt`` (the sampled nominal loop
        of :func:`~rhonn_mj.control.normal_form.check_sampled_loop` on ``y^(rho) = f0 +
        g0 u``, where f0 cancels), ``g0`` not a finite number > 0, ``f0`` not finite, bad
        limits.
    """

    kind = "hgo_fl"
    Config = HGOFLConfig
    needs_truth = False
    nominal_gain = "g0"  # the setting that holds its prior of g

    def __init__(
        self,
        config: HGOFLConfig,
        *,
        relative_degree: int,
        dt: float,
        u_limits: tuple[float, float] = (-np.inf, np.inf),
        nsim: int = 1,
    ) -> None:
        rho = self._init_common(config, relative_degree, dt, nsim)

        k_obs, k_ctrl = observer_gain(config, rho), control_gain(config, rho)
        g0 = check_positive(config.g0, "controller.g0")
        f0 = config.f0
        if not (isinstance(f0, int | float) and np.isfinite(f0)):
            raise ValueError(f"controller.f0 must be a finite number, got {f0!r}")
        observer, control = gain_settings(config)
        check_sampled_loop(
            k_obs, k_ctrl, g0, self.dt, observer=observer, control=control, nominal="controller.g0"
        )
        u_min, u_max = input_limits(config, u_limits)
        self.k_obs, self.k_ctrl = k_obs, k_ctrl
        self.f0, self.g0 = float(f0), g0
        self.u_limits = (u_min, u_max)
        self._params = np.concatenate(
            [np.array([self.dt, self.f0, self.g0, u_min, u_max]), k_obs, k_ctrl]
        )

        self._xh = np.zeros((self.nsim, rho))
        self._init_outputs(
            (
                U,
                SATURATED,
                Signal("u_main", "control", label="u_main (eq. 25, unsaturated)"),
                *state_estimates(rho),
                Signal("f_hat", "f_estimate", label="f0 (fixed)", estimates="f"),
                Signal("g_hat", "g_estimate", label="g0 (fixed)", estimates="g"),
            )
        )
        self.reset()
        # Compile (or load from numba's cache) now, not inside the first control step.
        _step(
            self._y.copy(),
            np.zeros((1, rho + 1)),
            self._xh.copy(),
            self._params,
            self.outputs.copy(),
        )

    @property
    def x_hat(self) -> np.ndarray:
        """(nsim, rho) observer state (a view)."""
        return self._xh

    def reset(self) -> None:
        """Observer at zero (the RHONN's initial state)."""
        self._xh[:] = 0.0
        self.outputs[:] = 0.0

    def _kernel(self, y: np.ndarray, reference: np.ndarray) -> bool:
        return _step(y, reference, self._xh, self._params, self.outputs)

    def kernel_args(self):
        """``(kernel, args)`` for a compiled loop (:meth:`ControllerBase.kernel_args`)."""
        return _step_rows, (self._xh, self._params, self.outputs)
