"""The plant's truth channel: the true normal-form state and the true f, g of eq. (6).

The loop records the true state of every run through :meth:`MujocoTruth.state`; only
the oracle (:mod:`rhonn_mj.control.oracle`) is handed a :class:`MujocoTruth` to
control with. The normal form ``x_rho' = f(x) + g(x) u`` is read off MuJoCo's forward
dynamics on a separate ``MjData`` holding a copy of the current state (the simulation
is untouched), by finite differences:

- rho = 2, an actuator without dynamics: ``a(u) = q''`` at the current q, q' and
  disturbance; ``g = (a(u0 + h) - a(u0 - h)) / 2h``, ``f = a(u0) - g u0`` (exact for a
  control-affine plant; u0 the last control).
- rho = 3, an actuator with first-order dynamics (``dyntype="filter"``, activation
  ``w``): ``x = [q, q', q'']`` and ``q''' = da/dq q' + da/dq' q'' + da/dw w'`` with
  ``w' = (u - w)/tau`` affine in u, so ``g = da/dw dw'/du`` and ``f = q''' - g u``
  at ``u = 0`` (partial derivatives by central differences).

The disturbance d(t) is part of the truth (the oracle is the upper bound of what any
controller could do at this control period and these input limits); its derivative,
which enters ``q'''`` on rho = 3, is not.
"""

from __future__ import annotations

import mujoco
import numpy as np

__all__ = ["MujocoTruth"]


class MujocoTruth:
    """The truth of a :class:`~rhonn_mj.plant.mujoco_plant.MujocoPlant` for the oracle.

    Parameters
    ----------
    plant : the plant (its model, data, actuated joint and relative degree)
    disturbance : (N,) the disturbance torque table of the run, indexed by control step

    Raises
    ------
    ValueError
        If the plant's relative degree and actuator give no normal form this channel can
        evaluate: rho = 2 needs an actuator without dynamics, rho = 3 a first-order
        (filter) actuator; rho = 1 is not supported.
    """

    def __init__(self, plant, disturbance: np.ndarray) -> None:
        m = plant.model
        rho = plant.relative_degree
        act_adr = int(m.actuator_actadr[plant.actuator_id])
        lag = act_adr >= 0 and m.actuator_dyntype[plant.actuator_id] == mujoco.mjtDyn.mjDYN_FILTER
        if rho == 2 and act_adr >= 0:
            raise ValueError(
                f"controller.kind=computed_torque: actuator {plant.actuator_name!r} has its own "
                "dynamics, so with it the plant's relative degree is 3, not "
                "plant.relative_degree=2; the truth channel cannot give f and g of a rho = 2 "
                "normal form (set plant.relative_degree=3)"
            )
        if rho == 3 and not lag:
            raise ValueError(
                f"controller.kind=computed_torque: plant.relative_degree=3 needs a first-order "
                f"(dyntype filter) actuator; {plant.actuator_name!r} has none, so the truth "
                "channel cannot give f and g"
            )
        if rho not in (2, 3):
            raise ValueError(
                f"controller.kind=computed_torque: the truth channel gives f and g for "
                f"plant.relative_degree 2 or 3, got {rho}"
            )
        self.plant = plant
        self.rho = rho
        self.act_adr = act_adr
        self.disturbance = disturbance
        self.dt = plant.control_period
        self._probe = mujoco.MjData(m)

    def state(self, out: np.ndarray) -> np.ndarray:
        """The true normal-form state (as recorded)."""
        return self.plant.true_state(out)

    def _accel(self, qpos, qvel, act, ctrl, d) -> tuple[float, float]:
        """q'' of the actuated dof, and the activation's rate, at the given state."""
        p, m, plant = self._probe, self.plant.model, self.plant
        p.qpos[:] = qpos
        p.qvel[:] = qvel
        if act is not None:
            p.act[:] = act
        p.ctrl[:] = ctrl
        p.qfrc_applied[:] = 0.0
        p.qfrc_applied[plant.dof] = d
        mujoco.mj_forward(m, p)
        rate = float(p.act_dot[self.act_adr]) if self.act_adr >= 0 else 0.0
        return float(p.qacc[plant.dof]), rate

    def normal_form(self, t: float) -> tuple[np.ndarray, float, float]:
        """``(x, f, g)`` at the current state and time ``t``: x the true normal-form state
        of the current instant, and ``x_rho' = f + g u``."""
        plant, d = self.plant, self.plant.data
        k = min(int(round(t / self.dt)), self.disturbance.size - 1)
        dist = float(self.disturbance[k])
        qpos, qvel = d.qpos.copy(), d.qvel.copy()
        act = d.act.copy() if self.act_adr >= 0 else None
        ctrl = d.ctrl.copy()
        a, dof, qa = plant.actuator_id, plant.dof, plant.qpos_adr
        if self.rho == 2:
            h = 1e-3 * max(1.0, abs(ctrl[a]))
            lo, hi = ctrl.copy(), ctrl.copy()
            lo[a] -= h
            hi[a] += h
            a_lo, _ = self._accel(qpos, qvel, act, lo, dist)
            a_hi, _ = self._accel(qpos, qvel, act, hi, dist)
            a0, _ = self._accel(qpos, qvel, act, ctrl, dist)
            g = (a_hi - a_lo) / (2 * h)
            x = np.array([qpos[qa], qvel[dof]])
            return x, a0 - g * ctrl[a], g
        # rho = 3: x = [q, q', q''] now, jerk from the chain rule (module docstring)
        zero = ctrl.copy()
        zero[a] = 0.0
        a0, rate0 = self._accel(qpos, qvel, act, zero, dist)
        hq, hv, hw = 1e-6, 1e-5, 1e-4 * max(1.0, abs(act[self.act_adr]))
        dq = self._diff(qpos, qa, hq, lambda x: self._accel(x, qvel, act, zero, dist)[0])
        dv = self._diff(qvel, dof, hv, lambda x: self._accel(qpos, x, act, zero, dist)[0])
        dw = self._diff(act, self.act_adr, hw, lambda x: self._accel(qpos, qvel, x, zero, dist)[0])
        one = zero.copy()
        one[a] = 1.0
        _, rate1 = self._accel(qpos, qvel, act, one, dist)
        x = np.array([qpos[qa], qvel[dof], a0])
        f = dq * qvel[dof] + dv * a0 + dw * rate0
        g = dw * (rate1 - rate0)
        return x, f, g

    @staticmethod
    def _diff(base: np.ndarray, index: int, h: float, fn) -> float:
        up, down = base.copy(), base.copy()
        up[index] += h
        down[index] -= h
        return (fn(up) - fn(down)) / (2 * h)
