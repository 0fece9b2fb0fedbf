"""Baseline: a two-degree-of-freedom PID on the output error, tuned by one bandwidth.

One sampled-data step of :class:`PIDController`, at control period ``dt``, given the
sensed output ``y_k`` and the reference ``r = [y_d, y_d', ..., y_d^(rho)]`` at ``t_k``::

    v_k    = a v_(k-1) + b (y_k - y_(k-1))          # filtered derivative of y, Tustin
    e_k    = y_d - y_k
    u_p    = kp e_k
    u_i    = I_k                                    # ki * integral of e, back-calculated
    u_d    = kd (y_d' - v_k)                        # derivative of e, y' filtered only
    u_ff   = y_d^(rho_d) / b0                       # if feedforward
    u_cmd  = u_p + u_i + u_d + u_ff
    u_k    = clip(u_cmd, u_min, u_max)
    I_(k+1) = I_k + dt (ki e_k + kt (u_k - u_cmd))  # back-calculation, forward Euler

with ``a = (2 - N dt) / (2 + N dt)``, ``b = 2 N / (2 + N dt)``: the Tustin (bilinear)
discretization of the derivative filter ``v = N s / (s + N) y`` of bandwidth
``N = derivative_filter`` [rad/s] (Åström & Hägglund 2006, ch. 3; Tustin keeps
the filter stable for every ``N dt``).

Choices, and why:

- The derivative acts on the error, but only the measurement goes through the filter:
  the reference's derivative ``y_d'`` is known exactly (it is part of ``r``), so
  ``e' = y_d' - y'`` is estimated as ``y_d' - v``. This is derivative-on-measurement
  (no kick when the reference moves) plus the exact reference derivative, so the filter
  adds no lag to the tracking of a smooth reference.
- Anti-windup by back-calculation (Åström & Hägglund 2006, ch. 3, "integrator
  windup"): while the control saturates, the integrator is driven toward the value that
  makes ``u_cmd = u`` at rate ``kt = antiwindup`` [1/s]. The default follows their rule
  of thumb for the tracking time constant, ``T_t = sqrt(T_i T_d)``, i.e.
  ``kt = sqrt(ki / kd)`` (``ki / kp = 1 / T_i`` for a PI), capped at ``1 / dt``;
  ``antiwindup = 0`` turns it off (plain integration).
- Feedforward of the reference's highest derivative of the design model,
  ``y_d^(rho_d) / b0``: the inverse of the nominal model ``y^(rho_d) = b0 u``, the
  companion of the bandwidth rule below (the ADRC and the RHONN controller feed the
  same ``y_d^(rho)`` forward). ``feedforward = false`` gives the plain error-feedback PID.
- The first step after :meth:`PIDController.reset` takes ``y_(-1) = y_0`` and
  ``v_(-1) = 0`` (plant at rest, no derivative kick from the initial output).

Tuning rule (bandwidth parameterization, as Gao 2003 does for the ADRC): the gains place
every pole of the nominal loop ``b0 / s^rho_d`` under the (unfiltered) PID at
``-omega``, ``omega = bandwidth``:

- ``rho_d = 2`` (the arm, ``x'' = f + g u`` with nominal ``g = b0``):
  ``(s + omega)^3 = s^3 + 3 omega s^2 + 3 omega^2 s + omega^3`` gives
  ``kd = 3 omega / b0``, ``kp = 3 omega^2 / b0``, ``ki = omega^3 / b0``;
- ``rho_d = 1``: a PI from ``(s + omega)^2``: ``kp = 2 omega / b0``,
  ``ki = omega^2 / b0``, ``kd = 0``;
- ``rho = 3``: a PID has three gains and cannot place the four poles of ``b0 / s^3``
  (its loop ``s^4 + b0 (kd s^2 + kp s + ki)`` lacks the ``s^3`` term, so it is never
  Hurwitz). The design is then on the ``rho_d = 2`` reading of the plant (the
  helicopter rig with its actuator lag ignored: ``b0`` is the lag-free input gain
  ``L/J``), the feedforward uses ``y_d''``, and the lag is unmodelled dynamics.

So ``rho_d = min(rho, 2)``. Explicit ``kp``, ``ki``, ``kd`` (each null by default)
override the rule one by one. Whatever the gains, the nominal closed loop with the
derivative filter, ``s^(rho_d+1) (s + N) + b0 (kp s (s + N) + ki (s + N) + kd N s^2)``
(without the factor ``s`` when ``ki = 0``), must be Hurwitz, and the sampled loop (the
design model discretized exactly with zero-order hold, this controller at ``dt``) must
have spectral radius < 1; both are checked in the constructor. The filter moves the
poles off ``-omega``: the arm's values (omega = 50, N = 200) give
``-25.8 +- 14.0j, -74.2 +- 153.2j`` (:attr:`PIDController.nominal_poles`).

``b0`` is the prior of the input gain of the design model: for ``rho = 3`` that is the
gain of the ``rho = 2`` reading (rad s^-2 per unit u), not of the rho = 3 normal form.

References: K. J. Åström, T. Hägglund, *Advanced PID Control*, ISA, 2006; Z. Gao,
"Scaling and bandwidth-parameterization based controller tuning", Proc. ACC 2003.

State has a leading simulation axis (``nsim`` rows). Plain numpy + numba, no mujoco.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from rhonn_mj.control.base import (
    ControllerBase,
    ControllerConfig,
    check_nonneg,
    check_positive,
    input_limits,
)
from rhonn_mj.control.normal_form import chain_zoh, check_hurwitz, tracking_error_matrix
from rhonn_mj.sim.protocols import SATURATED, Signal, U

__all__ = ["PIDConfig", "PIDController", "pid_gains"]


@dataclass
class PIDConfig(ControllerConfig):
    """Settings of :class:`PIDController`; the defaults are the arm's tuned values.

    ``bandwidth`` is omega [rad/s] of the tuning rule (the RHONN arm preset's control
    poles, -50), ``b0`` the nominal input gain of ``y^(rho_d) = b0 u`` (the RHONN's
    ``g_init``, 2), ``derivative_filter`` the filter's bandwidth N [rad/s] (the RHONN's
    observer poles, -200), ``antiwindup`` the back-calculation gain kt [1/s] (null: the
    rule ``sqrt(ki / kd)``; 0: off), ``kp``/``ki``/``kd`` explicit gains (null: the rule).
    """

    kind: str = "pid"
    bandwidth: float = 50.0
    b0: float = 2.0
    derivative_filter: float = 200.0
    feedforward: bool = True
    antiwindup: float | None = None
    kp: float | None = None
    ki: float | None = None
    kd: float | None = None


#: The columns of :attr:`PIDController.outputs`.
_SIGNALS = (
    U,
    SATURATED,
    Signal("u_p", "pid_terms", label="kp e"),
    Signal("u_i", "pid_terms", label="ki int e (back-calculated)"),
    Signal("u_d", "pid_terms", label="kd (y_d' - y'_filtered)"),
    Signal("u_ff", "pid_terms", label="y_d^(rho_d) / b0"),
)

# Layout of the packed parameter vector handed to the compiled step.
_DT, _KP, _KI, _KD, _KT, _FA, _FB, _FF, _UMIN, _UMAX, _RHOD = range(11)
_NPARAM = 11
# Layout of a row of the state: integrator, previous output, filtered derivative, started.
_I, _YPREV, _V, _STARTED = range(4)
_NSTATE = 4


@numba.njit(cache=True)
def _step(y, ref, state, p, out):  # pragma: no cover - compiled
    """One PID step for every simulation; returns False if anything went non-finite.

    y (nsim,), ref (1 or nsim, rho+1), state (nsim, 4) = [I, y_prev, v, started],
    p the packed parameters, out (nsim, 6): the signals of :data:`_SIGNALS`.
    """
    dt = p[_DT]
    rho_d = int(p[_RHOD])
    finite = True
    for i in range(state.shape[0]):
        r = ref[i] if ref.shape[0] > 1 else ref[0]
        s = state[i]
        o = out[i]
        yi = y[i]
        if s[_STARTED] == 0.0:  # first step: no derivative kick from y_(-1) = 0
            s[_YPREV] = yi
            s[_V] = 0.0
            s[_STARTED] = 1.0
        v = p[_FA] * s[_V] + p[_FB] * (yi - s[_YPREV])  # Tustin: v = N s / (s + N) y
        e = r[0] - yi
        u_p = p[_KP] * e
        u_i = s[_I]
        u_d = p[_KD] * (r[1] - v)
        u_ff = p[_FF] * r[rho_d]
        u_cmd = u_p + u_i + u_d + u_ff
        u = min(max(u_cmd, p[_UMIN]), p[_UMAX])
        s[_I] = u_i + dt * (p[_KI] * e + p[_KT] * (u - u_cmd))  # back-calculation
        s[_YPREV] = yi
        s[_V] = v
        o[0] = u
        o[1] = 1.0 if u != u_cmd else 0.0
        o[2] = u_p
        o[3] = u_i
        o[4] = u_d
        o[5] = u_ff
        if not (np.isfinite(u_cmd) and np.isfinite(s[_I]) and np.isfinite(v)):
            finite = False
    return finite


@numba.njit(cache=True)
def _step_rows(y, ref, args, lo, hi):  # pragma: no cover - compiled
    """:func:`_step` of rows ``lo:hi`` (the kernel of :meth:`PIDController.kernel_args`)."""
    state, p, out = args
    return _step(y[lo:hi], ref, state[lo:hi], p, out[lo:hi])


def pid_gains(rho_d: int, omega: float, b0: float) -> tuple[float, float, float]:
    """``(kp, ki, kd)`` placing every pole of ``b0 / s^rho_d`` under the PID at ``-omega``.

    ``rho_d = 2``: ``(3 omega^2, omega^3, 3 omega) / b0`` from ``(s + omega)^3``;
    ``rho_d = 1``: the PI ``(2 omega, omega^2, 0) / b0`` from ``(s + omega)^2``.
    """
    if rho_d == 1:
        return 2.0 * omega / b0, omega**2 / b0, 0.0
    if rho_d == 2:
        return 3.0 * omega**2 / b0, omega**3 / b0, 3.0 * omega / b0
    raise ValueError(f"a PID places the poles of b0 / s^rho_d for rho_d = 1, 2 only, got {rho_d}")


def _polynomial_companion(coeffs_descending: np.ndarray) -> np.ndarray:
    """The companion matrix of a polynomial (highest power first), leading term made 1."""
    c = np.asarray(coeffs_descending, dtype=float)
    c = c / c[0]
    return tracking_error_matrix(c[1:][::-1])  # characteristic polynomial s^n + ... + c_n


class PIDController(ControllerBase):
    """PID with filtered derivative, back-calculation anti-windup and feedforward.

    Parameters
    ----------
    config : PIDConfig
    relative_degree : int
        rho of the plant; the design model has ``rho_d = min(rho, 2)`` (module docstring).
    dt : float
        Control period [s].
    u_limits : (float, float)
        Input range used when ``config.u_min``/``u_max`` are unset.
    nsim : int
        Number of simulations driven in lockstep (leading axis of the state).

    Raises
    ------
    ValueError
        Naming the setting: bandwidth, b0 or derivative filter not finite and > 0,
        a negative or non-finite explicit gain or anti-windup gain, a nominal closed loop
        that is not Hurwitz (or not stable once sampled at ``dt``), bad limits.
    """

    kind = "pid"
    Config = PIDConfig
    needs_truth = False
    nominal_gain = "b0"  # the setting that holds its prior of the input gain g

    def __init__(
        self,
        config: PIDConfig,
        *,
        relative_degree: int,
        dt: float,
        u_limits: tuple[float, float] = (-np.inf, np.inf),
        nsim: int = 1,
    ) -> None:
        rho = self._init_common(config, relative_degree, dt, nsim)
        self.rho_design = min(rho, 2)

        omega = check_positive(config.bandwidth, "controller.bandwidth")
        b0 = check_positive(config.b0, "controller.b0")
        n_f = check_positive(config.derivative_filter, "controller.derivative_filter")
        rule = pid_gains(self.rho_design, omega, b0)
        gains = []
        for name, value in zip(("kp", "ki", "kd"), rule, strict=True):
            explicit = getattr(config, name)
            if explicit is not None:
                value = check_nonneg(explicit, f"controller.{name}")
            gains.append(value)
        kp, ki, kd = gains
        if config.antiwindup is None:
            if ki == 0.0:
                kt = 0.0
            elif kd > 0.0:
                kt = np.sqrt(ki / kd)  # T_t = sqrt(T_i T_d)
            elif kp > 0.0:
                kt = ki / kp  # T_t = T_i
            else:
                kt = 1.0 / self.dt
            kt = min(kt, 1.0 / self.dt)
        else:
            kt = check_nonneg(config.antiwindup, "controller.antiwindup")
            if not kt * self.dt < 2.0:
                raise ValueError(
                    "controller.antiwindup: the back-calculation gain times sim.control_period "
                    f"must be < 2 (forward-Euler stability while saturated), got {kt} * "
                    f"{self.dt} = {kt * self.dt:.4g}"
                )
        self.kp, self.ki, self.kd, self.kt = float(kp), float(ki), float(kd), float(kt)
        self.b0 = b0
        self.derivative_filter = n_f
        self._check_nominal_loop()
        u_min, u_max = input_limits(config, u_limits)
        self.u_limits = (u_min, u_max)

        p = np.zeros(_NPARAM)
        p[_DT], p[_KP], p[_KI], p[_KD], p[_KT] = self.dt, kp, ki, kd, kt
        p[_FA] = (2.0 - n_f * self.dt) / (2.0 + n_f * self.dt)
        p[_FB] = 2.0 * n_f / (2.0 + n_f * self.dt)
        p[_FF] = 1.0 / b0 if config.feedforward else 0.0
        p[_UMIN], p[_UMAX], p[_RHOD] = u_min, u_max, self.rho_design
        self._params = p

        self._state = np.zeros((self.nsim, _NSTATE))
        self._init_outputs(_SIGNALS)
        self.reset()
        # Compile (or load from numba's cache) now, not inside the first control step.
        _step(self._y.copy(), np.zeros((1, rho + 1)), self._state.copy(), p, self.outputs.copy())

    def _check_nominal_loop(self) -> None:
        """The nominal loop on ``b0 / s^rho_d`` must be stable, continuous and sampled."""
        kp, ki, kd, b0 = self.kp, self.ki, self.kd, self.b0
        n_f, r = self.derivative_filter, self.rho_design
        setting = (
            "controller.bandwidth (or the explicit controller.kp/ki/kd): the nominal closed "
            f"loop b0/s^{r} with the PID and its derivative filter"
        )
        # s^(r+1) (s + N) + b0 (kp s (s + N) + ki (s + N) + kd N s^2), highest power first
        lag = np.array([1.0, n_f])
        plant = np.polymul(np.eye(1, r + 2).ravel(), lag)
        ctrl = kp * np.polymul([1.0, 0.0], lag) + ki * np.array([0.0, 1.0, n_f])
        ctrl = ctrl + np.array([kd * n_f, 0.0, 0.0])
        poly = np.polyadd(plant, b0 * ctrl)
        if ki == 0.0:  # the integrator state is then decoupled: drop its root at s = 0
            poly = poly[:-1]
        self.nominal_poles = check_hurwitz(_polynomial_companion(poly), setting=setting)
        loop = self.nominal_discrete_loop()
        if ki == 0.0:  # likewise the integrator's eigenvalue 1
            loop = np.delete(np.delete(loop, r, axis=0), r, axis=1)
        radius = max(abs(np.linalg.eigvals(loop)))
        if not radius < 1.0:
            raise ValueError(
                f"{setting}, sampled at sim.control_period = {self.dt} s, is unstable "
                f"(spectral radius {radius:.6g} >= 1); lower the bandwidth"
            )

    def nominal_discrete_loop(self) -> np.ndarray:
        """The transition matrix of the sampled nominal loop, state ``[x, I, y_prev, v]``.

        ``x`` (rho_d) is the design model ``y^(rho_d) = b0 u`` discretized with zero-order
        hold (:func:`chain_zoh`), the rest this controller's state, unsaturated, at zero
        reference.
        """
        r = self.rho_design
        phi, gam = chain_zoh(r, self.b0, self.dt)
        fa = (2.0 - self.derivative_filter * self.dt) / (2.0 + self.derivative_filter * self.dt)
        fb = 2.0 * self.derivative_filter / (2.0 + self.derivative_filter * self.dt)

        def advance(s: np.ndarray) -> np.ndarray:
            x, integ, y_prev, v_prev = s[:r], s[r], s[r + 1], s[r + 2]
            y = x[0]
            v = fa * v_prev + fb * (y - y_prev)
            u = -self.kp * y + integ - self.kd * v
            return np.concatenate([phi @ x + gam * u, [integ - self.dt * self.ki * y, y, v]])

        eye = np.eye(r + 3)
        return np.column_stack([advance(eye[:, j]) for j in range(r + 3)])

    def reset(self) -> None:
        """Integrator at zero; the first step takes the output it sees as the previous one."""
        self._state[:] = 0.0
        self.outputs[:] = 0.0

    @property
    def integrator(self) -> np.ndarray:
        """(nsim,) the integral term I (in units of u; a view)."""
        return self._state[:, _I]

    def _kernel(self, y: np.ndarray, reference: np.ndarray) -> bool:
        return _step(y, reference, self._state, self._params, self.outputs)

    def kernel_args(self):
        """``(kernel, args)`` for a compiled loop (:meth:`ControllerBase.kernel_args`)."""
        return _step_rows, (self._state, self._params, self.outputs)
