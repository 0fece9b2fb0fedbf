"""The oracle: computed torque on the TRUE state and the TRUE model. A reference, not a rival.

This is the ONLY controller in the suite that is handed the plant's truth
(``needs_truth = True``; :mod:`rhonn_mj.control.registry` gives it the plant's
:class:`~rhonn_mj.plant.truth.MujocoTruth`). It reads no sensor: its ``y`` argument is
ignored. Every table and figure that lists it marks it as the oracle: what exact
feedback linearization reaches with its error poles (``K_c``, the presets') at this
control period and these input limits, not a baseline a model-free controller competes
with. It is not a bound on what a controller can reach: one with faster error poles can
track closer (on the ideal-sensor arm the tuned PID and ADRC of
``docs/comparison/comparison.md``, poles near 88 rad/s, beat it).

One step at ``t_k``, with ``(x, f, g) = truth.normal_form(t_k)`` the true normal-form
state ``x = [y, y', ..., y^(rho-1)]`` at ``t_k`` and the true ``f``, ``g`` of
``y^(rho) = f + g u`` there (the disturbance torque of the period included)::

    e = x_d - x,   x_d = r[:rho]
    u = clip((-f + y_d^(rho) + K_c^T e) / g, u_min, u_max)       # eq. (25), exact f, g, x

held over the control period (zero-order hold). With a continuous-time control the
tracking error would obey ``e^(rho) = -K_c^T e`` exactly; what is left is the sampling
(f, g, d and y_d^(rho) drift during the held period) and the input limits.

The truth channel calls MuJoCo's forward dynamics a few times per step (three
``mj_forward`` for rho = 2, eight for rho = 3), so this step is plain Python: a numba
kernel would not make it faster.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rhonn_mj.control.base import (
    ControllerBase,
    ControllerConfig,
    control_gain,
    input_limits,
)
from rhonn_mj.sim.protocols import SATURATED, Signal, U, state_estimates

__all__ = ["ComputedTorqueConfig", "ComputedTorqueController"]


@dataclass
class ComputedTorqueConfig(ControllerConfig):
    """Settings of :class:`ComputedTorqueController`; the defaults are the arm's.

    ``control_gain`` is K_c of eq. (25) (``K_c[i]`` multiplies the i-th derivative of
    the error), the RHONN preset's of the same plant family: on the arm poles at -50,
    double, ``[2500, 100]``.
    """

    kind: str = "computed_torque"
    control_gain: list[float] = field(default_factory=lambda: [2500.0, 100.0])


class ComputedTorqueController(ControllerBase):
    """Computed-torque (exact feedback linearization) on the true state and model: the oracle.

    THE ONLY CONTROLLER GIVEN THE TRUTH: the true normal-form state, the true f and g and
    the disturbance, every step, from the plant's truth channel. Report it as an upper
    bound, never as a competitor.

    Parameters
    ----------
    config : ComputedTorqueConfig
    relative_degree : int
        rho; K_c must have this length and the truth channel this relative degree.
    dt : float
        Control period [s] (the truth channel indexes the disturbance by time itself).
    u_limits : (float, float)
        Input range used when ``config.u_min``/``u_max`` are unset.
    nsim : int
        Must be 1: the truth channel is that of one plant.
    truth : :class:`~rhonn_mj.plant.truth.MujocoTruth`
        The plant's truth channel; its ``normal_form(t)`` returns ``(x, f, g)``.

    Raises
    ------
    ValueError
        Naming the setting: rho < 1, K_c of the wrong length or not Hurwitz, bad limits,
        nsim != 1, no truth channel or one of another relative degree. (A plant whose
        truth gives no f and g is refused by the truth channel itself, when built.)
    """

    kind = "computed_torque"
    Config = ComputedTorqueConfig
    needs_truth = True
    nominal_gain = None  # no prior of g: it is handed the true g

    def __init__(
        self,
        config: ComputedTorqueConfig,
        *,
        relative_degree: int,
        dt: float,
        u_limits: tuple[float, float] = (-np.inf, np.inf),
        nsim: int = 1,
        truth,
    ) -> None:
        if nsim != 1:
            raise ValueError(
                f"controller.kind=computed_torque: nsim must be 1 (the oracle reads the truth "
                f"channel of one plant), got nsim={nsim}"
            )
        if truth is None or not callable(getattr(truth, "normal_form", None)):
            raise ValueError(
                "controller.kind=computed_torque needs the plant's truth channel (truth=...)"
            )
        rho = self._init_common(config, relative_degree, dt, nsim)
        truth_rho = getattr(truth, "rho", rho)
        if truth_rho != rho:
            raise ValueError(
                f"controller.kind=computed_torque: the truth channel is of relative degree "
                f"{truth_rho}, the controller of plant.relative_degree={rho}"
            )
        self.truth = truth
        k_ctrl = control_gain(config, rho)
        self.k_ctrl = k_ctrl
        self._kc = [float(k) for k in k_ctrl]  # python floats: the step is scalar code
        self.u_limits = input_limits(config, u_limits)
        self._init_outputs(
            (
                U,
                SATURATED,
                Signal("u_main", "control", label="u_main (eq. 25, unsaturated)"),
                *state_estimates(rho),  # the true state it used
                Signal("f_hat", "f_estimate", label="f (true, oracle)", estimates="f"),
                Signal("g_hat", "g_estimate", label="g (true, oracle)", estimates="g"),
            )
        )
        self._row = self.outputs[0]

    def reset(self) -> None:
        """Nothing to reset but the outputs: the oracle has no state of its own."""
        self.outputs[:] = 0.0

    def step(self, t: float, y, reference: np.ndarray) -> np.ndarray:
        """Return the computed torque to hold over the next control period.

        Parameters
        ----------
        t : float
            Time [s]; the truth channel's disturbance is looked up at it.
        y : float or (1,)
            IGNORED: the oracle reads the true state from the truth channel.
        reference : (rho + 1,) or (1, rho + 1)
            ``[y_d, y_d', ..., y_d^(rho)]`` at time t.

        Returns
        -------
        u : (1,) applied control (a view of :attr:`outputs`; copy to keep it).

        Raises
        ------
        FloatingPointError
            If the truth or the control is non-finite, or the true g is zero.
        """
        x, f, g = self.truth.normal_form(t)
        r = reference[0] if reference.ndim == 2 else reference
        rho, kc, o = self.rho, self._kc, self._row
        ke = 0.0
        for j in range(rho):
            xj = float(x[j])
            ke += kc[j] * (float(r[j]) - xj)
            o[3 + j] = xj
        o[3 + rho] = f
        o[4 + rho] = g
        num = -f + float(r[rho]) + ke
        if not (g != 0.0 and np.isfinite(g) and np.isfinite(num)):
            raise FloatingPointError(
                f"computed_torque: non-finite truth or g = 0 at t = {t:.6g} s (f = {f}, g = {g})"
            )
        u_cmd = num / g
        u_min, u_max = self.u_limits
        u = min(max(u_cmd, u_min), u_max)
        o[0] = u
        o[1] = 1.0 if u != u_cmd else 0.0
        o[2] = u_cmd
        return self.outputs[:, 0]
