"""Baseline: linear active disturbance rejection control (LADRC), bandwidth-parameterized.

The plant is read as the nominal chain ``y^(rho) = F + b0 u``: everything but ``b0 u``,
the unknown dynamics, the disturbance and the input-gain error, is lumped into the
total disturbance ``F`` (for the normal form ``x_rho' = f + g u``, ``F = f + (g - b0) u``).
An extended-state observer (ESO) of order ``rho + 1`` estimates
``z = [y, y', ..., y^(rho-1), F]`` from ``y`` and the applied ``u`` (Han 2009; Gao 2003)::

    z' = A z + B b0 u + L (y - z_1),         L = observer_gain_at(rho + 1, omega_o)
    u  = (y_d^(rho) + K_c^T (x_d - z[:rho]) - z[rho]) / b0,
                                             K_c = control_gain_at(rho, omega_c)
    u  <- clip(u, u_min, u_max)              # the ESO is driven by the applied u

with (A, B) the Brunovsky pair of size rho + 1 with B = e_rho (the input enters the
rho-th state, F is the last), ``x_d = [y_d, ..., y_d^(rho-1)]`` and every observer
pole at ``-omega_o``, every tracking-error pole at ``-omega_c``: Gao's bandwidth
parameterization, ``(s + omega_o)^(rho+1)`` and ``(s + omega_c)^rho``. The control
law is the standard tracking form with reference feedforward; with a perfect ESO it
cancels F and leaves ``e^(rho) = -K_c^T e``.

Discretization: one forward-Euler step of length ``dt`` per control period with u held
(zero-order hold), as the RHONN observer does. The control ``u_k`` uses the estimate
``z_k`` from the samples up to ``y_(k-1)``; ``y_k`` then updates it to ``z_(k+1)``.
Measured (the sampled nominal loop: the chain discretized exactly, this ESO and law,
spectral radius), forward Euler is stable with margin far beyond what the presets use:
rho = 2, omega_c = omega_o / 4: 0.958 at omega_o dt = 0.2, 0.948 at 0.25, 0.902 at 0.5,
unstable (1.43) at 1.0; rho = 3, omega_c / omega_o = 10 / 130: 0.986 at 0.2, 0.983 at
0.25, 0.967 at 0.5. An observer discretized with zero-order hold on ``[u, y]`` is no
better (rho = 3: 0.997 at 0.25, unstable at 0.5), so no exact discretization is used.
The constructor checks the sampled nominal loop (:meth:`ADRCController.nominal_discrete_loop`)
and raises naming ``controller.observer_bandwidth`` if it is unstable.

The first step after :meth:`ADRCController.reset` starts the ESO at ``z = [y_0, 0, ..., 0]``
(the measured output, the plant at rest, no disturbance known).

The estimate of F is reported as ``f_hat`` with ``estimates="f"``, so plots and
estimation errors compare it with the plant's true f. It is not f: it estimates
``f + (g - b0) u``, so it differs from the true f by ``(g - b0) u`` wherever the nominal
``b0`` is not the true g (the label says so).

References: Z. Gao, "Scaling and bandwidth-parameterization based controller tuning",
Proc. American Control Conference 2003, 4989-4996; J. Han, "From PID to active
disturbance rejection control", IEEE Trans. Ind. Electron. 56(3), 2009, 900-906.

State has a leading simulation axis (``nsim`` rows). Plain numpy + numba, no mujoco.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from rhonn_mj.control.base import ControllerBase, ControllerConfig, check_positive, input_limits
from rhonn_mj.control.normal_form import (
    check_hurwitz,
    check_sampled_loop,
    control_gain_at,
    observer_gain_at,
    observer_matrix,
    sampled_nominal_loop,
    tracking_error_matrix,
)
from rhonn_mj.sim.protocols import SATURATED, Signal, U, state_estimates

__all__ = ["ADRCConfig", "ADRCController"]


@dataclass
class ADRCConfig(ControllerConfig):
    """Settings of :class:`ADRCController`; the defaults are the arm's tuned values.

    ``controller_bandwidth`` is omega_c [rad/s] (the RHONN arm preset's control poles,
    -50), ``observer_bandwidth`` omega_o [rad/s] (its observer poles, -200), ``b0`` the
    nominal input gain of ``y^(rho) = F + b0 u`` (its ``g_init``, 2).
    """

    kind: str = "adrc"
    controller_bandwidth: float = 50.0
    observer_bandwidth: float = 200.0
    b0: float = 2.0


# Layout of the packed parameter vector: scalars, then L (rho + 1), then K_c (rho).
_DT, _B0, _UMIN, _UMAX = range(4)
_NSCALAR = 4


@numba.njit(cache=True)
def _step(y, ref, state, started, p, out):  # pragma: no cover - compiled
    """One ADRC step for every simulation; returns False if anything went non-finite.

    y (nsim,), ref (1 or nsim, rho+1), state (nsim, rho+1) = z, started (nsim,) flags,
    p packed parameters, out (nsim, 3 + rho): u, saturated, then z at the sampling
    instant (before this step's update): x1_hat .. x_rho_hat, f_hat.
    """
    rho = state.shape[1] - 1
    dt = p[_DT]
    b0 = p[_B0]
    lo = p[_NSCALAR : _NSCALAR + rho + 1]
    kc = p[_NSCALAR + rho + 1 : _NSCALAR + 2 * rho + 1]
    finite = True
    for i in range(state.shape[0]):
        r = ref[i] if ref.shape[0] > 1 else ref[0]
        z = state[i]
        o = out[i]
        if started[i] == 0.0:  # start the ESO at the measured output
            z[0] = y[i]
            started[i] = 1.0
        for j in range(rho + 1):
            o[2 + j] = z[j]
        fb = 0.0
        for j in range(rho):
            fb += kc[j] * (r[j] - z[j])
        u_cmd = (r[rho] + fb - z[rho]) / b0
        u = min(max(u_cmd, p[_UMIN]), p[_UMAX])
        err = y[i] - z[0]
        # ESO, forward Euler: z_j += dt (z_(j+1) + L_j err); z_rho' gets b0 u; F' = L err.
        for j in range(rho - 1):
            z[j] += dt * (z[j + 1] + lo[j] * err)
        z[rho - 1] += dt * (z[rho] + b0 * u + lo[rho - 1] * err)
        z[rho] += dt * lo[rho] * err
        o[0] = u
        o[1] = 1.0 if u != u_cmd else 0.0
        if not np.isfinite(u_cmd):
            finite = False
        for j in range(rho + 1):
            if not np.isfinite(z[j]):
                finite = False
    return finite


@numba.njit(cache=True)
def _step_rows(y, ref, args, lo, hi):  # pragma: no cover - compiled
    """:func:`_step` of rows ``lo:hi`` (the kernel of :meth:`ADRCController.kernel_args`)."""
    state, started, p, out = args
    return _step(y[lo:hi], ref, state[lo:hi], started[lo:hi], p, out[lo:hi])


class ADRCController(ControllerBase):
    """Linear ADRC: extended-state observer plus bandwidth-parameterized feedback.

    Parameters
    ----------
    config : ADRCConfig
    relative_degree : int
        rho of the nominal chain; the ESO has rho + 1 states.
    dt : float
        Control period [s]; the ESO is integrated at this period (forward Euler).
    u_limits : (float, float)
        Input range used when ``config.u_min``/``u_max`` are unset.
    nsim : int
        Number of simulations driven in lockstep (leading axis of the state).

    Raises
    ------
    ValueError
        Naming the setting: a bandwidth or b0 not finite and > 0, gains that are not
        Hurwitz, a sampled nominal loop that is unstable at ``dt``, bad limits.
    """

    kind = "adrc"
    Config = ADRCConfig
    needs_truth = False
    nominal_gain = "b0"  # the setting that holds its prior of the input gain g

    def __init__(
        self,
        config: ADRCConfig,
        *,
        relative_degree: int,
        dt: float,
        u_limits: tuple[float, float] = (-np.inf, np.inf),
        nsim: int = 1,
    ) -> None:
        rho = self._init_common(config, relative_degree, dt, nsim)

        omega_c = check_positive(config.controller_bandwidth, "controller.controller_bandwidth")
        omega_o = check_positive(config.observer_bandwidth, "controller.observer_bandwidth")
        self.b0 = check_positive(config.b0, "controller.b0")
        self.k_ctrl = control_gain_at(rho, omega_c)
        self.k_obs = observer_gain_at(rho + 1, omega_o)
        check_hurwitz(tracking_error_matrix(self.k_ctrl), setting="controller.controller_bandwidth")
        check_hurwitz(observer_matrix(self.k_obs), setting="controller.observer_bandwidth")
        check_sampled_loop(
            self.k_obs,
            self.k_ctrl,
            self.b0,
            self.dt,
            observer="controller.observer_bandwidth",
            control="controller.controller_bandwidth",
            nominal="controller.b0",
        )
        u_min, u_max = input_limits(config, u_limits)
        self.u_limits = (u_min, u_max)

        scalars = np.zeros(_NSCALAR)
        scalars[[_DT, _B0, _UMIN, _UMAX]] = self.dt, self.b0, u_min, u_max
        self._params = np.concatenate([scalars, self.k_obs, self.k_ctrl])
        self._state = np.zeros((self.nsim, rho + 1))
        self._started = np.zeros(self.nsim)
        self._init_outputs(
            (
                U,
                SATURATED,
                *state_estimates(rho),
                Signal(
                    "f_hat",
                    "f_estimate",
                    label=f"ESO z{rho + 1}: total disturbance F = f + (g - b0) u",
                    estimates="f",
                ),
            )
        )
        self.reset()
        # Compile (or load from numba's cache) now, not inside the first control step.
        _step(
            self._y.copy(),
            np.zeros((1, rho + 1)),
            self._state.copy(),
            self._started.copy(),
            self._params,
            self.outputs.copy(),
        )

    def nominal_discrete_loop(self) -> np.ndarray:
        """Transition matrix of the sampled nominal loop, state ``[x (rho), z (rho + 1)]``.

        The plant ``y^(rho) = b0 u`` (F = 0) discretized exactly with zero-order hold, the
        forward-Euler ESO and the control law at zero reference, unsaturated.
        """
        return sampled_nominal_loop(self.k_obs, self.k_ctrl, self.b0, self.dt)

    @property
    def z(self) -> np.ndarray:
        """(nsim, rho + 1) ESO state ``[y, ..., y^(rho-1), F]`` estimates (a view)."""
        return self._state

    def reset(self) -> None:
        """ESO at zero; the first step sets its first state to the measured output."""
        self._state[:] = 0.0
        self._started[:] = 0.0
        self.outputs[:] = 0.0

    def _kernel(self, y: np.ndarray, reference: np.ndarray) -> bool:
        return _step(y, reference, self._state, self._started, self._params, self.outputs)

    def kernel_args(self):
        """``(kernel, args)`` for a compiled loop (:meth:`ControllerBase.kernel_args`)."""
        return _step_rows, (self._state, self._started, self._params, self.outputs)
