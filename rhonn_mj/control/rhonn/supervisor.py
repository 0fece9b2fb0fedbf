"""The supervisory controller (paper eq. 30-38), with the corrected sign.

With the tracking error ``e = x_d - x`` and the ideal control
``u* = (-f + y_d^(rho) + K_c^T e) / g``, the error obeys (eq. 33, sign corrected)::

    e' = Lambda e + b_g (u* - u_mn - I* u_s),      Lambda = A - B K_c^T

and ``V3 = e^T P1 e / 2`` with ``Lambda^T P1 + P1 Lambda = -Q1`` (eq. 35) decreases
whenever ``I* = 1`` and::

    u_s = sat(e^T P1 B / (phi |P1 B|)) [ (f^U + |y_d^(rho)| + |K_c^T e|) / g_L + |u_mn| ]  (37)

Deviations from the paper, and why:

- The sign of eq. (37) is ``+`` and the bracket has the ``|y_d^(rho)|`` term: eq.
  (32)-(33) have a sign slip, and the paper's ``u_s`` makes ``V3`` grow
  (docs/paper_notes.md#sign-slip-in-the-error-equation).
- ``sgn(e^T P1 b_g)`` is written ``sgn(e^T P1 B)``: g > 0, so the two agree, and the
  latter needs no knowledge of g.
- ``sgn`` is replaced by a saturation with a boundary layer of width ``phi``
  (``phi = 0`` gives back the pure ``sgn``): sampled at the control period the
  discontinuous law can chatter (docs/paper_notes.md#chattering-of-the-discontinuous-supervisor);
  on ``supervisor_poor_init`` the two give the same numbers (README). The layer is measured
  along the unit vector ``P1 B / |P1 B|``, so ``phi`` is in the units of e (rad on the
  arm) whatever the scale of P1.
- Only y is measured: ``e_1 = y_d - y`` uses the sensed output, and the higher
  components come from a *model-free* linear observer of the same gain,
  ``xi' = A xi + K_o (y - xi_1)``, ``e_i = y_d^(i-1) - xi_i``, not from the RHONN
  observer: that one is driven by ``W^T z`` and ``u``, so exactly when the weights are
  poor (when the supervisor is needed) a large ``u_s`` makes its ``x_hat_2`` wrong, and
  with it the direction and size of ``u_s``. Measured on the arm with ``g_init = 30``:
  all-time max tracking error 861 mrad with ``x_hat``, 38 mrad with ``xi`` (and the Q1
  below), 289 mrad without supervisor.
- ``Q1`` (eq. 35) defaults to ``diag(K_c[0], 1, ..., 1)``, not I: only the direction of
  ``P1 B`` matters, and with Q1 = I and ``K_c = [2500, 100]`` the switching variable is
  ``e_2 + 0.04 e_1``, a surface whose pole at -0.04/s freezes the position error once the
  supervisor engages. ``diag(K_c[0], 1)`` gives ``e_2 + (K_c[1] / 2) e_1``, whose pole
  (-50/s) matches the closed loop's.
- The indicator measures ``|y_d - y|`` by default (``norm: output``), the measured part
  of e; ``norm: full`` uses ``||e||`` as the paper does, which engages the supervisor
  whenever the velocity estimate is off by M_e rad/s (23-90 % of the time on the arm).

The smooth indicator of eq. (38) ramps from 0 at ``||e|| = a`` to 1 at ``||e|| = M_e``.

Sizing it on a sampled plant with a noisy e (the helicopter rig, rho = 3,
``conf/controller/heli_rhonn.yaml`` derives each value): with honest bounds the bracket
of eq. (37) is many times the input range (rig: ~150 N against +-10 N), so outside the
boundary layer u_s is a relay and inside it a linear feedback ``(F / phi) s`` of gain
``k = F / phi``. With the arm's 10 mrad layer that gain makes the sampled loop through
the e_rho component of ``P1 B / |P1 B|`` (the noisiest estimate, from xi) far faster
than the sampling and the observer, so the relay follows the estimate's noise and the
thrust's duty cycle stops holding the disturbance: on the light rig the supervisor was
then on 99 % of the time. Sizing rule: pick Q1 so that the supervisor-only loop
``e^(rho) = -g k p^T e`` (p = P1 B / |P1 B|) is stable over the widest range of g k,
then phi so that its fastest pole ``g_max k p_rho`` stays below the observer's poles and
``g_min k`` above the stability limit; a and M_e above the adaptive loop's own errors.

The functions here are the numpy reference; the controller's compiled step evaluates
the same expressions.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from rhonn_mj.control.normal_form import brunovsky, tracking_error_matrix

__all__ = ["lyapunov_p1", "indicator", "supervisory_control"]


def lyapunov_p1(k_ctrl: np.ndarray, q1: np.ndarray | float = 1.0) -> np.ndarray:
    """P1 solving ``Lambda^T P1 + P1 Lambda = -Q1`` (eq. 35) with scipy.

    ``q1`` is a scalar (Q1 = q1 I), a diagonal (rho,) or a (rho, rho) positive-definite
    matrix. Only the direction of P1 B is used, so a scalar q1 has no effect; the
    controller's default Q1 = diag(K_c[0], 1, ..., 1) makes (rho = 2) e^T P1 B
    proportional to (K_c[1]/2) e_1 + e_2, where Q1 = I gives e_2 + (K_c[1]/K_c[0]) e_1,
    a surface with a pole at -K_c[1]/K_c[0] (-0.04/s for K_c = [2500, 100]).
    """
    lam = tracking_error_matrix(np.asarray(k_ctrl, dtype=float))
    rho = lam.shape[0]
    q = np.asarray(q1, dtype=float)
    q = q * np.eye(rho) if q.ndim == 0 else (np.diag(q) if q.ndim == 1 else q)
    if q.shape != (rho, rho) or np.any(np.linalg.eigvalsh((q + q.T) / 2) <= 0):
        raise ValueError(
            f"controller.supervisor.q1 must be a positive scalar or a positive-definite "
            f"{rho}x{rho} matrix, got {q1!r}"
        )
    # scipy solves a X + X a^H = q, so a = Lambda^T, q = -Q1.
    return scipy.linalg.solve_continuous_lyapunov(lam.T, -q)  # eq. (35)


def indicator(e_norm: np.ndarray | float, a: float, m_e: float) -> np.ndarray:
    """Continuous indicator I* of eq. (38): 0 below a, 1 above M_e, linear between."""
    return np.clip((np.asarray(e_norm, dtype=float) - a) / (m_e - a), 0.0, 1.0)  # eq. (38)


def supervisory_control(
    e: np.ndarray,
    u_main: np.ndarray | float,
    yd_rho: np.ndarray | float,
    *,
    p1: np.ndarray,
    k_ctrl: np.ndarray,
    f_upper: float,
    g_lower: float,
    boundary_layer: float,
) -> np.ndarray:
    """u_s of eq. (37) (sign corrected, ``sgn`` smoothed); ``e`` is (..., rho)."""
    _, b, _ = brunovsky(len(k_ctrl))
    p1b = p1 @ b
    s = e @ (p1b / np.linalg.norm(p1b))
    direction = np.sign(s) if boundary_layer <= 0 else np.clip(s / boundary_layer, -1.0, 1.0)
    magnitude = (f_upper + np.abs(yd_rho) + np.abs(e @ k_ctrl)) / g_lower + np.abs(u_main)
    return direction * magnitude  # eq. (37), corrected sign
