"""A PD controller with a filtered derivative, brought to rhonn_mj as a plug-in.

One step at control period ``dt``, given the sensed output ``y_k`` and the reference
``r = [y_d, y_d', ..., y_d^(rho)]`` at ``t_k``, with ``rho_d = min(rho, 2)``::

    v_k   = (v_(k-1) + N (y_k - y_(k-1))) / (1 + N dt)   # filtered y', backward Euler
    e     = y_d - y_k,   e' = y_d' - v_k                 # y_d' is exact, y' filtered
    u_cmd = (kp e + kd e' + y_d^(rho_d)) / b0            # feedforward of the design model
    u_k   = clip(u_cmd, u_min, u_max)

``v = N s / (s + N) y`` is the derivative filter of bandwidth ``N = derivative_filter``
[rad/s]; the first step after ``reset()`` takes ``y_(-1) = y_0``, ``v_(-1) = 0`` (no
derivative kick). The gains place both poles of the design model ``y'' = b0 u`` under
the unfiltered PD at ``-omega`` (``omega = bandwidth``): ``(s + omega)^2`` gives
``kp = omega^2``, ``kd = 2 omega``. Without an integral term a constant disturbance
(gravity on the arm) leaves a steady error of about ``f / omega^2``.

Two classes, the same law:

- :class:`PDController` (kind ``pd``) is plain numpy and has no ``kernel_args()``: the
  suite runs it on its Python reference loop (and says so once);
- :class:`CompiledPDController` (kind ``pd_numba``) steps the numba kernel
  :func:`pd_rows` and hands it to the suite's compiled loop through ``kernel_args()``.

The contract both follow is rhonn_mj's ``ControllerClass`` / ``Controller`` protocols
(``rhonn_mj.sim.protocols``; ``docs/own_controller.md`` in rhonn_mj).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from rhonn_mj.control.base import ControllerConfig, check_positive, input_limits
from rhonn_mj.sim.protocols import SATURATED, Signal, U

__all__ = ["PDConfig", "PDController", "PDNumbaConfig", "CompiledPDController", "pd_rows"]


@dataclass
class PDConfig(ControllerConfig):
    """Settings of :class:`PDController` (``controller.*``); the defaults suit the
    paper's arm (``x'' = -9.8 sin x + 2 u``).

    ``bandwidth`` omega [rad/s] (both error poles at ``-omega``), ``b0`` the prior of the
    input gain g (the arm's 2), ``derivative_filter`` N [rad/s], ``feedforward`` the
    term ``y_d^(rho_d) / b0``. ``u_min``/``u_max`` (from ControllerConfig): the input
    range, null for the actuator's.
    """

    kind: str = "pd"
    bandwidth: float = 50.0
    b0: float = 2.0
    derivative_filter: float = 200.0
    feedforward: bool = True


@dataclass
class PDNumbaConfig(PDConfig):
    """Settings of :class:`CompiledPDController`: those of :class:`PDConfig`."""

    kind: str = "pd_numba"


#: The columns of ``outputs``: u and the saturation flag first (the suite's contract),
#: then the filtered derivative, the estimate of x2 = y' (plotted against the truth).
SIGNALS = (
    U,
    SATURATED,
    Signal("x2_hat", "observer", label="filtered y'", estimates="x2"),
)

# Packed parameters and the layout of a row of the state.
_DT, _KP, _KD, _FF, _INV_B0, _UMIN, _UMAX, _N, _A, _RHOD = range(10)
_YPREV, _V, _STARTED = range(3)


@numba.njit(cache=True)
def pd_rows(y, ref, args, lo, hi):  # pragma: no cover - compiled
    """The PD step of rows ``lo:hi``: the compiled kernel (``kernel(y, ref, args, lo,
    hi) -> bool``, False if anything went non-finite) of :class:`CompiledPDController`.

    ``args = (state (nsim, 3), p (10,), outputs (nsim, 3))``, ``ref`` (1, rho + 1).
    """
    state, p, out = args
    r = ref[0]
    rho_d = int(p[_RHOD])
    finite = True
    for i in range(lo, hi):
        yi = y[i]
        if state[i, _STARTED] == 0.0:
            state[i, _YPREV] = yi
            state[i, _V] = 0.0
            state[i, _STARTED] = 1.0
        v = (state[i, _V] + p[_N] * (yi - state[i, _YPREV])) * p[_A]
        e = r[0] - yi
        ed = r[1] - v
        u_cmd = (p[_KP] * e + p[_KD] * ed + p[_FF] * r[rho_d]) * p[_INV_B0]
        u = min(max(u_cmd, p[_UMIN]), p[_UMAX])
        state[i, _YPREV] = yi
        state[i, _V] = v
        out[i, 0] = u
        out[i, 1] = 1.0 if u != u_cmd else 0.0
        out[i, 2] = v
        if not (np.isfinite(u_cmd) and np.isfinite(v)):
            finite = False
    return finite


class PDController:
    """PD with a filtered derivative, in numpy; no compiled step (the module docstring).

    Parameters
    ----------
    config : PDConfig
    relative_degree : int
        rho of the plant (>= 2); the design model is ``y^(rho_d) = b0 u``,
        ``rho_d = min(rho, 2)``.
    dt : float
        Control period [s].
    u_limits : (float, float)
        The actuator's input range, used where ``config.u_min``/``u_max`` are null.
    nsim : int
        Rows (simulations) driven in lockstep.

    Raises
    ------
    ValueError
        Naming the setting, for a value the law cannot take (before the first step).
    """

    kind = "pd"
    Config = PDConfig
    nominal_gain = "b0"  # the setting holding the prior of g (compare's poor-prior case)

    def __init__(
        self,
        config: PDConfig,
        *,
        relative_degree: int,
        dt: float,
        u_limits: tuple[float, float] = (-np.inf, np.inf),
        nsim: int = 1,
    ) -> None:
        rho = int(relative_degree)
        if rho < 2:
            raise ValueError(
                f"plant.relative_degree: the PD needs a relative degree >= 2, got {rho}"
            )
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"sim.control_period must be > 0, got {dt}")
        if nsim < 1:
            raise ValueError(f"nsim must be >= 1, got {nsim}")
        omega = check_positive(config.bandwidth, "controller.bandwidth")
        b0 = check_positive(config.b0, "controller.b0")
        n_f = check_positive(config.derivative_filter, "controller.derivative_filter")
        if not omega * dt < 0.1:
            raise ValueError(
                f"controller.bandwidth ({omega} rad/s) times sim.control_period ({dt} s) must "
                "be < 0.1: the PD is designed in continuous time"
            )
        self.config = config
        self.dt = float(dt)
        self.nsim = int(nsim)
        self.rho_design = min(rho, 2)
        self.u_limits = input_limits(config, u_limits)
        p = np.zeros(10)
        p[_DT], p[_KP], p[_KD] = dt, omega**2, 2.0 * omega
        p[_FF] = 1.0 if config.feedforward else 0.0
        p[_INV_B0] = 1.0 / b0
        p[_UMIN], p[_UMAX] = self.u_limits
        p[_N], p[_A] = n_f, 1.0 / (1.0 + n_f * dt)
        p[_RHOD] = self.rho_design
        self._params = p
        self._state = np.zeros((self.nsim, 3))
        self._y = np.zeros(self.nsim)
        self.signals = SIGNALS
        self.outputs = np.zeros((self.nsim, len(SIGNALS)))
        self.reset()

    def reset(self) -> None:
        """Back to the start: the next step takes the output it sees as the previous one."""
        self._state[:] = 0.0
        self.outputs[:] = 0.0

    def step(self, t: float, y, reference: np.ndarray) -> np.ndarray:
        """One control period; returns ``outputs[:, 0]``, the control to hold (a view).

        Raises ``FloatingPointError`` if the control or the filter went non-finite.
        """
        p, s, out = self._params, self._state, self.outputs
        self._y[:] = y
        y = self._y
        r = reference[0] if reference.ndim == 2 else reference
        first = s[:, _STARTED] == 0.0
        s[first, _YPREV] = y[first]
        s[first, _V] = 0.0
        s[first, _STARTED] = 1.0
        v = (s[:, _V] + p[_N] * (y - s[:, _YPREV])) * p[_A]
        e = r[0] - y
        ed = r[1] - v
        u_cmd = (p[_KP] * e + p[_KD] * ed + p[_FF] * r[self.rho_design]) * p[_INV_B0]
        u = np.minimum(np.maximum(u_cmd, p[_UMIN]), p[_UMAX])
        s[:, _YPREV] = y
        s[:, _V] = v
        out[:, 0] = u
        out[:, 1] = u != u_cmd
        out[:, 2] = v
        if not (np.all(np.isfinite(u_cmd)) and np.all(np.isfinite(v))):
            raise FloatingPointError(f"PD state became non-finite at t = {t:.6g} s")
        return out[:, 0]


class CompiledPDController(PDController):
    """:class:`PDController` stepped by the numba kernel :func:`pd_rows`, which
    ``kernel_args()`` hands to the suite's compiled loop."""

    kind = "pd_numba"
    Config = PDNumbaConfig

    def step(self, t: float, y, reference: np.ndarray) -> np.ndarray:
        """One control period (the kernel, every row); as :meth:`PDController.step`."""
        self._y[:] = y
        ref = reference if reference.ndim == 2 else reference[None, :]
        if not pd_rows(self._y, ref, self.kernel_args()[1], 0, self.nsim):
            raise FloatingPointError(f"PD state became non-finite at t = {t:.6g} s")
        return self.outputs[:, 0]

    def kernel_args(self):
        """``(kernel, args)``: the compiled step and the live arrays it works on."""
        return pd_rows, (self._state, self._params, self.outputs)
