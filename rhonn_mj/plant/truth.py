"""The plant's truth channel: the true normal-form state and the true f, g of eq. (6).

The loop records the true state of every run through :meth:`MujocoTruth.state`; only
the oracle (:mod:`rhonn_mj.control.oracle`) is handed a :class:`MujocoTruth` to
control with. The normal form ``x_rho' = f(x) + g(x) u`` is read off MuJoCo's forward
dynamics on separate ``MjData`` holding a copy of the current state (the simulation
is untouched), by finite differences:

- rho = 2, an actuator without dynamics: ``a(u) = q''`` at the current q, q' and
  disturbance; ``g = (a(u_b) - a(u_a)) / (u_b - u_a)`` with ``u_a``, ``u_b`` inside
  the control range (MuJoCo clamps ``ctrl`` to it), ``f = a(u0) - g u0`` at the last
  control ``u0`` (exact for a control-affine plant).
- rho = 3, an actuator with first-order dynamics (``dyntype="filter"``, activation
  ``w``, ``actearly`` false): ``x = [q, q', q'']`` and the jerk
  ``da/dq q' + da/dq' q'' + da/dw w'`` with ``w' = (u - w)/tau`` affine in u, so
  ``g = da/dw dw'/du`` and f is the jerk at ``u = 0`` (partial derivatives by central
  differences).

Dry friction (``frictionloss``) is a soft constraint in MuJoCo: near zero velocity it
acts as a stiff damper that absorbs small torque changes, so a local finite difference
there (stiction, e.g. the yaw rig holding a heading) gives a g ten times too small and
a large, jumpy f. The derivatives (g, and the Jacobian part of f on rho = 3) are
therefore taken on a copy of the model with friction loss disabled: the ideal Coulomb
friction of the normal form (``models/heli_yaw_rig/README.md``), whose force
``F_c sgn(q')`` is constant while sliding. The friction force itself stays in ``q''``
(so in x3 on rho = 3 and in f on rho = 2).

The disturbance d(t) is part of the truth (the oracle is exact feedback linearization on
the true model at this control period and these input limits): on rho = 2 it is
in f; on rho = 3 it is in x3 = q'' and its rate is in f, ``da/dd d'``. The loop holds
d over each control period (zero-order hold, ``d_k`` on ``[t_k, t_k+1)``), so q''
jumps by ``da/dd (d_k+1 - d_k)`` at ``t_k+1``; this channel reads x3 after the jump
and puts the coming jump into f as the rate ``d' = (d_k+1 - d_k) / dt`` over the
period (a one-sample look-ahead in the disturbance table, zero at its last sample), so
that a control that makes ``x3' = f + g u`` follow the reference also absorbs it.
Without that term the oracle only reacts to gusts and turbulence after they have
moved x3, through K_c alone (on the rig at K_c poles -10: 0.39 deg RMS on heli_course,
heli_yaw_light, three times the RHONN's).
"""

from __future__ import annotations

import copy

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
        (filter) actuator without ``actearly``; rho = 1 is not supported.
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
        if rho == 3 and m.actuator_actearly[plant.actuator_id]:
            raise ValueError(
                f"controller.kind=computed_torque: actuator {plant.actuator_name!r} has "
                "actearly set (its force uses the next activation, so u reaches q'' within "
                "one physics step); the truth channel's rho = 3 normal form needs actearly "
                "false"
            )
        self.plant = plant
        self.rho = rho
        self.act_adr = act_adr
        self.disturbance = disturbance
        self.dt = plant.control_period
        self._probe = mujoco.MjData(m)
        # Derivatives on the model without friction loss (module docstring: stiction).
        smooth = m
        if np.any(m.dof_frictionloss > 0) or np.any(m.tendon_frictionloss > 0):
            smooth = copy.copy(m)
            smooth.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_FRICTIONLOSS)
        self._smooth = smooth
        self._probe_smooth = mujoco.MjData(smooth)
        # Two controls inside the range (MuJoCo clamps ctrl to a limited ctrlrange).
        a = plant.actuator_id
        if m.actuator_ctrllimited[a]:
            lo, hi = (float(v) for v in m.actuator_ctrlrange[a])
            self._u_range = (lo, hi)
            self._u_a, self._u_b = lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo)
        else:
            self._u_range = (-np.inf, np.inf)
            self._u_a, self._u_b = 0.0, 1.0

    def state(self, out: np.ndarray) -> np.ndarray:
        """The true normal-form state (as recorded)."""
        return self.plant.true_state(out)

    def _accel(self, qpos, qvel, act, ctrl, d, *, smooth=False) -> tuple[float, float]:
        """q'' of the actuated dof, and the activation's rate, at the given state.

        ``smooth``: on the model without friction loss (for the derivatives).
        """
        plant = self.plant
        p, m = (self._probe_smooth, self._smooth) if smooth else (self._probe, plant.model)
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
        of the current instant, and ``x_rho' = f + g u`` with the disturbance of the
        control period that starts at ``t``."""
        plant, d = self.plant, self.plant.data
        k = min(max(int(round(t / self.dt)), 0), self.disturbance.size - 1)
        dist = float(self.disturbance[k])
        qpos, qvel = d.qpos.copy(), d.qvel.copy()
        act = d.act.copy() if self.act_adr >= 0 else None
        a, dof, qa = plant.actuator_id, plant.dof, plant.qpos_adr
        u_a, u_b = self._u_a, self._u_b
        ctrl_a, ctrl_b = d.ctrl.copy(), d.ctrl.copy()
        ctrl_a[a], ctrl_b[a] = u_a, u_b
        self._probe.qacc_warmstart[:] = d.qacc_warmstart  # solve from where the sim does
        if self.rho == 2:
            u0 = min(max(float(d.ctrl[a]), self._u_range[0]), self._u_range[1])
            ctrl0 = d.ctrl.copy()
            ctrl0[a] = u0
            acc_a, _ = self._accel(qpos, qvel, act, ctrl_a, dist, smooth=True)
            acc_b, _ = self._accel(qpos, qvel, act, ctrl_b, dist, smooth=True)
            acc0, _ = self._accel(qpos, qvel, act, ctrl0, dist)
            g = (acc_b - acc_a) / (u_b - u_a)
            x = np.array([qpos[qa], qvel[dof]])
            return x, acc0 - g * u0, g
        # rho = 3: x = [q, q', q''] now (q'' with friction), the jerk by the chain rule
        acc0, rate_a = self._accel(qpos, qvel, act, ctrl_a, dist)
        acc_s, rate_b = self._accel(qpos, qvel, act, ctrl_b, dist, smooth=True)
        hq, hv, hw = 1e-6, 1e-5, 1e-4 * max(1.0, abs(act[self.act_adr]))

        def smooth_acc(qp, qv, ac):
            return self._accel(qp, qv, ac, ctrl_a, dist, smooth=True)[0]

        dq = self._diff(qpos, qa, hq, lambda x: smooth_acc(x, qvel, act))
        dv = self._diff(qvel, dof, hv, lambda x: smooth_acc(qpos, x, act))
        dw = self._diff(act, self.act_adr, hw, lambda x: smooth_acc(qpos, qvel, x))
        # q'' is affine in d (and, actearly false, independent of ctrl): da/dd at d + 1
        dd = self._accel(qpos, qvel, act, ctrl_b, dist + 1.0, smooth=True)[0] - acc_s
        d_rate = 0.0
        if k + 1 < self.disturbance.size:
            d_rate = (float(self.disturbance[k + 1]) - dist) / self.dt
        x = np.array([qpos[qa], qvel[dof], acc0])
        g = dw * (rate_b - rate_a) / (u_b - u_a)
        f = dq * qvel[dof] + dv * acc0 + dw * rate_a + dd * d_rate - g * u_a
        return x, f, g

    @staticmethod
    def _diff(base: np.ndarray, index: int, h: float, fn) -> float:
        up, down = base.copy(), base.copy()
        up[index] += h
        down[index] -= h
        return (fn(up) - fn(down)) / (2 * h)
