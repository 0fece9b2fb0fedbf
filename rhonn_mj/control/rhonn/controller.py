"""The model-free controller: RHONN observer, adaptive law, feedback linearization, supervisor.

One sampled-data step of :class:`RHONNController`, at control period ``dt``, given only
the sensed output ``y`` and the reference ``r = [y_d, y_d', ..., y_d^(rho)]``::

    z      = z(x_hat)                                              # eq. (9)-(11)
    W2    <- W2 + (g_min - W2^T z) z / |z|^2   if W2^T z < g_min    # guard (deviation)
    e_hat  = x_d - x_hat,   x_d = r[:rho]
    u_mn   = (-W1^T z + y_d^(rho) + K_c^T e_hat) / (W2^T z)         # eq. (25), (29)
    xi'    = A xi + K_o (y - xi_1)                                  # model-free, for e only
    e      = [y_d - y, x_d[1:] - xi[1:]]                            # only y is sensed
    I*     = clip((|e| - a) / (M_e - a), 0, 1)                      # eq. (38)
    u_s    = sat(e^T P1 B / phi) [(f^U + |y_d^(rho)| + |K_c^T e|)/g_L + |u_mn|]  # eq. (37)
    u      = clip(u_mn + I* u_s, u_min, u_max)                      # eq. (30) + input limits
    y~     = y - C^T x_hat
    x_hat' = A x_hat + B (W1^T z + W2^T z u) + K_o y~               # eq. (15)
    W1'    = Gamma1 z y~ - kappa1 Gamma1 W1                         # eq. (17), sign: below
    W2'    = Gamma2 z u y~ - kappa2 Gamma2 W2                       # eq. (17)

and ``x_hat, W1, W2`` advance by one forward-Euler step of length ``dt`` with u held
(zero-order hold), which is what a sampled-data implementation on a real controller
does.

The robust modifications of the adaptive law (:class:`RobustConfig`, all off by
default, so the arm's presets run the law above) change the last two lines to::

    z      = z(x_f),  x_f' = w_f (x_hat - x_f)          if regressor_filter w_f > 0
    y~_d   = y~ - delta sgn(y~), frozen if |y~| <= delta   # dead zone: no update at all
    m^2    = 1 + nu |z|^2 (1 + u^2)                         # normalization
    W1'    = Gamma1 (z y~_d / m^2 - kappa1 W1 - kappa_e1 |y~_d| W1)    # e-modification
    W2'    = Gamma2 (z u y~_d / m^2 - kappa2 W2 - kappa_e2 |y~_d| W2)
    W_i   <- Proj_{|W_i| <= M_i}(W_i)                       # ball, or Lavretsky-Wise operator

with W1's bias weight kept on the plain law (17) when ``exempt_bias`` (it is the
extended state of an extended-state observer when Gamma1 is fast), and the regressor
optionally built from the first ``regressor_states`` observer states only.
:func:`reference_step` is the plain-numpy reference of the whole step.

Deviations from the paper, and why:

- Two gains: ``K_o`` (observer, eq. 15) and ``K_c`` (controller, eq. 25). The paper uses
  one K = [300, 600] for both roles; read literally that tracks poorly
  (docs/paper_notes.md#one-gain-k-in-two-roles), so they are separate settings (the
  ``paper_literal`` preset sets both to the printed K).
- The guard on ``W2^T z``: eq. (25) divides by it and nothing in the paper keeps it
  away from zero. Before each step W2 is projected onto the half-space
  ``{W2 : W2^T z >= g_min}`` for the current z (the minimum-norm correction), so the
  division is always by at least ``g_min > 0``.
- The adaptive law (17) is written for the weight errors; the update of the weights
  themselves has the opposite sign (docs/paper_notes.md#sign-of-the-adaptive-law).
- ``Gamma1``, ``Gamma2`` are scalar multiples of the identity, as in the paper's
  simulation (``diag[1e4]``, ``diag[1e3]``).
- Input saturation is applied to the commanded control, and the observer and the
  adaptive law are driven by the applied (saturated) control.

Controller state has a leading simulation axis: ``x_hat`` is (nsim, rho) and the weights
(nsim, L), so the same compiled step serves one plant or many in lockstep. This module
is plain numpy + numba and never imports mujoco.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np

from rhonn_mj.control.base import (
    ControllerBase,
    PoleGainsConfig,
    check_nonneg,
    check_positive,
    control_gain,
    gain_settings,
    input_limits,
    observer_gain,
)
from rhonn_mj.control.normal_form import brunovsky, check_sampled_loop
from rhonn_mj.control.rhonn.dead_zone import UnstableObserverError, sensor_dead_zone
from rhonn_mj.control.rhonn.regressor import monomial_exponents, regressor
from rhonn_mj.control.rhonn.supervisor import indicator, lyapunov_p1, supervisory_control
from rhonn_mj.sim.protocols import SATURATED, Signal, U, state_estimates

__all__ = [
    "RegressorConfig",
    "SupervisorConfig",
    "RobustConfig",
    "RHONNControllerConfig",
    "RHONNController",
    "reference_step",
]


@dataclass
class RegressorConfig:
    """Regressor of eq. (9)-(11).

    ``alpha``, ``beta``, ``eps`` shape the sigmoid (eq. 10); ``terms`` lists the
    exponent rows ``d(k)`` explicitly, else every product of the rho sigmoids up to
    total degree ``order`` is used, plus the constant term if ``bias``. The defaults are
    the arm's: the six products of order <= 2 of the logistic sigmoids, with bias.
    """

    alpha: float = 1.0  # eq. (10): logistic sigmoid
    beta: float = 1.0
    eps: float = 0.0
    order: int = 2
    bias: bool = True
    terms: list[list[int]] | None = None


@dataclass
class SupervisorConfig:
    """Supervisory control of eq. (30)-(38); bounds ``|f| <= f_upper``, ``g >= g_lower``.

    ``norm`` is what the indicator I* (eq. 38) measures: ``"output"``, the sensed
    tracking error ``|y_d - y|`` (default), or ``"full"``, ``||e||`` of the whole error
    vector with its higher components from the observer (see
    :mod:`rhonn_mj.control.rhonn.supervisor`). ``boundary_layer`` is phi of the
    smoothed sgn, in the units of e. ``estimate`` is where the higher components of e
    come from: ``"model_free"``, the linear observer xi (default), or ``"rhonn"``, the
    RHONN observer's x_hat (for comparison). The bounds are the arm's (section 4).
    """

    enabled: bool = False
    f_upper: float = 10.0  # |f| <= f^U
    g_lower: float = 2.0  # g >= g_L
    m_e: float = 0.05  # eq. (38): I* = 1 beyond M_e
    a: float = 0.025  # eq. (38): I* = 0 below a
    boundary_layer: float = 0.01  # phi of the smoothed sgn in eq. (37)
    q1: list[float] | None = None  # diagonal of Q1 (eq. 35); None: diag(K_c[0], 1, ..., 1)
    norm: str = "output"
    estimate: str = "model_free"


@dataclass
class RobustConfig:
    """Robust modifications of the adaptive law (17); every default is off (the paper's law).

    The standard modifications of robust adaptive control (Ioannou & Sun, "Robust
    Adaptive Control", 1996, ch. 8; Lavretsky & Wise, "Robust and Adaptive Control",
    2013, ch. 11), each a setting, each in the compiled step and in
    :func:`reference_step`:

    - ``dead_zone``: width delta >= 0 [output unit] of a continuous dead zone on the
      output error: the weights are frozen (no gradient, no leakage) while
      ``|y~| <= delta``, and outside it the law is driven by ``y~ - delta sgn(y~)``
      (Ioannou & Sun 8.5.4). 0: off.
    - ``dead_zone_margin``: when set, the dead zone is sized from the sensor instead
      (``dead_zone`` must then be 0): ``delta = margin (||S||_1 q/2 + 4 ||S||_2 sigma)``,
      S the observer's output-error sensitivity, ``q = sensor_quantization``,
      ``sigma = sensor_noise_std`` (:mod:`rhonn_mj.control.rhonn.dead_zone`). The rig
      presets interpolate the two figures from the run's ``sensor`` group, so the width
      follows the sensor the run uses (an ideal sensor: 0, the dead zone off).
    - ``projection_w1``, ``projection_w2``: radii M1, M2 of the balls ``|W_i| <= M_i``
      the weights are kept in (null: off). ``projection: ball`` projects the weights
      back onto the ball after each Euler step (the orthogonal, discontinuous
      projection of discrete-time adaptive laws); ``smooth`` applies the
      Lavretsky-Wise operator to the update direction in the boundary layer
      ``M / sqrt(1 + eps) <= |W| <= M`` (``eps = projection_tolerance``), then the same
      ball as a safeguard against the Euler step's overshoot.
    - ``normalization``: nu >= 0, the gradient terms divided by
      ``m^2 = 1 + nu |phi|^2``, ``phi = [z, u z]`` the regressor of both laws, so
      ``|phi|^2 = |z|^2 (1 + u^2)`` (normalized adaptation). 0: off.
    - ``regressor_filter``: bandwidth w_f [rad/s] of a first-order low-pass
      ``x_f' = w_f (x_hat - x_f)`` between the observer and the regressor, z = z(x_f)
      (0: z(x_hat)); ``regressor_states``: how many observer states feed z (1: x_hat_1
      only, the measured output's estimate; null: all rho), with the products of
      ``controller.rhonn.order`` built over those states.
    - ``e_mod1``, ``e_mod2``: kappa_e >= 0 of e-modification (Narendra & Annaswamy),
      the leakage ``-kappa_e |y~| Gamma_i W_i``, beside the sigma-modification
      ``-kappa_i Gamma_i W_i`` of eq. (17). 0: off.
    - ``exempt_bias``: true exempts W1's bias weight (the constant regressor term,
      which with a fast Gamma1 is the extended state of an extended-state observer:
      the loop's integral action) from the dead zone, the normalization and
      e-modification: it follows eq. (17) with sigma-modification only. The
      projection bounds the whole vector either way; W2 is never exempt.
    """

    dead_zone: float = 0.0
    dead_zone_margin: float | None = None
    sensor_quantization: float = 0.0
    sensor_noise_std: float = 0.0
    projection: str = "ball"
    projection_w1: float | None = None
    projection_w2: float | None = None
    projection_tolerance: float = 0.1
    normalization: float = 0.0
    regressor_filter: float = 0.0
    regressor_states: int | None = None
    e_mod1: float = 0.0
    e_mod2: float = 0.0
    exempt_bias: bool = False


@dataclass
class RHONNControllerConfig(PoleGainsConfig):
    """Settings of :class:`RHONNController`; the defaults are the arm's tuned working set.

    ``observer_gain`` is K_o of eq. (15) (poles at -200, double), ``control_gain`` K_c
    of eq. (25) (``K_c[i]`` multiplies the i-th derivative of the error; poles at -50,
    double). ``gamma1`` is the printed Gamma1; ``gamma2`` (printed 1e3) and the leakage
    ``kappa1``, ``kappa2`` (printed 0.01) are smaller: README, deviation 2. ``g_init``
    sets the initial W2 so that ``W2^T z(0) = g_init`` (the arm's g_L); W1 starts at
    zero; ``g_min`` is the guard on ``W2^T z``.
    The gain settings are :class:`~rhonn_mj.control.base.PoleGainsConfig`'s.
    """

    kind: str = "rhonn"
    gamma1: float = 1.0e4
    gamma2: float = 100.0
    kappa1: float = 1.0e-4
    kappa2: float = 1.0e-4
    g_min: float = 0.1
    g_init: float = 2.0
    rhonn: RegressorConfig = field(default_factory=RegressorConfig)
    supervisor: SupervisorConfig = field(default_factory=SupervisorConfig)
    robust: RobustConfig = field(default_factory=RobustConfig)


#: The signals of every row of :attr:`RHONNController.outputs` before the observer
#: state (the state estimates x1_hat .. x_rho_hat follow them).
_SIGNALS = (
    U,
    SATURATED,
    Signal("u_main", "control", label="u_main (eq. 25)"),
    Signal("u_supervisor", "control", label="I* u_s (eq. 30)"),
    Signal(
        "indicator",
        "supervisor",
        label="indicator I* (eq. 38)",
        step=True,
        metric="supervisor_active_fraction",
        on="supervisor on",
        off="supervisor off",
    ),
    Signal("f_hat", "f_estimate", label="W1^T z", estimates="f"),
    Signal("g_hat", "g_estimate", label="W2^T z", estimates="g"),
    Signal("w1_norm", "weights", label="|W1|"),
    Signal("w2_norm", "weights", label="|W2|"),
    Signal(
        "adapting",
        "adaptation",
        label="adapting (|y~| outside the dead zone)",
        step=True,
        metric="adaptation_active_fraction",
    ),
    Signal(
        "projecting",
        "adaptation",
        label="projection active",
        step=True,
        metric="projection_active_fraction",
    ),
)
_NOUT = len(_SIGNALS)  # x_hat follows in outputs[:, _NOUT:]

# Layout of the packed parameter vector handed to the compiled step.
_DT, _ALPHA, _BETA, _EPS, _G1, _G2, _K1, _K2, _GMIN, _UMIN, _UMAX = range(11)
_SUP, _FU, _GL, _ME, _A, _PHI, _FULLNORM, _XHAT_E = range(11, 19)
_DZ, _EXBIAS, _PM1, _PM2, _PSMOOTH, _PEPS, _NU, _WF, _EM1, _EM2, _BIAS = range(19, 30)
_NSCALAR = 30


@numba.njit(cache=True, inline="always")  # a call costs more than its work
def _project(w, r, i, o_w, o_r, n, radius, smooth, eps):  # pragma: no cover - compiled
    """Lavretsky-Wise operator on the rate ``r[i, o_r:o_r+n]`` of ``w[i, o_w:o_w+n]``
    (in place) if ``smooth``; returns True if it changed the rate.
    ``f = ((1 + eps)|w|^2 - M^2) / (eps M^2)``."""
    if not (radius > 0.0 and smooth):
        return False
    n2 = 0.0
    wr = 0.0
    for k in range(n):
        n2 += w[i, o_w + k] * w[i, o_w + k]
        wr += w[i, o_w + k] * r[i, o_r + k]
    fval = ((1.0 + eps) * n2 - radius * radius) / (eps * radius * radius)
    if fval > 0.0 and wr > 0.0:
        c = min(fval, 1.0) * wr / n2
        for k in range(n):
            r[i, o_r + k] -= c * w[i, o_w + k]
        return True
    return False


@numba.njit(cache=True, inline="always")  # a call costs more than its work
def _clip_ball(w, i, o_w, n, radius):  # pragma: no cover - compiled
    """``w <- M w / |w|`` for ``w = w[i, o_w:o_w+n]`` if ``|w| > M > 0`` (projection
    onto the ball); True if clipped."""
    if not radius > 0.0:
        return False
    n2 = 0.0
    for k in range(n):
        n2 += w[i, o_w + k] * w[i, o_w + k]
    if n2 > radius * radius:
        scale = radius / np.sqrt(n2)
        for k in range(n):
            w[i, o_w + k] *= scale
        return True
    return False


@numba.njit(cache=True)
def _step(y, ref, state, p, exps, used, work, out, lo, hi):  # pragma: no cover - compiled
    """One control step for simulations ``lo:hi``; returns False if anything went
    non-finite.

    y (nsim,), ref (1 or nsim, rho+1), state (nsim, 3rho+2L) = [x_hat | W1 | W2 | xi | x_f],
    xi the model-free observer that gives the supervisor its e (see below), x_f the
    low-pass filtered observer states that feed the regressor when
    ``robust.regressor_filter > 0``, p packed parameters, exps (L, rho) exponents,
    out (nsim, _NOUT + rho): the signals of :data:`_SIGNALS`, then x_hat at the
    sampling instant (before this step's update); used (rho,) the states some term of
    z depends on (eq. 11), work (nsim, 3L + rho) per-row scratch [z | rate of W1 |
    rate of W2 | eta].

    Every array is indexed in place, never sliced: a view costs a reference count,
    which cost more than the arithmetic of the rig's bias-only step, and nothing is
    allocated per call (cost per row and step: ``experiments/bench.py``, key
    ``fleet_kernel_ns_per_row_step``).
    """
    n_terms, rho = exps.shape
    o_w1 = rho  # offsets in a row of state
    o_w2 = rho + n_terms
    o_xi = rho + 2 * n_terms
    o_xf = 2 * rho + 2 * n_terms
    o_r1 = n_terms  # offsets in a row of work (z at 0)
    o_r2 = 2 * n_terms
    o_eta = 3 * n_terms
    o_ko = _NSCALAR  # offsets in p
    o_kc = _NSCALAR + rho
    o_p1b = _NSCALAR + 2 * rho
    dt = p[_DT]
    dz = p[_DZ]
    wf = p[_WF]
    bias = int(p[_BIAS])
    smooth = p[_PSMOOTH] > 0.0
    finite = True
    for i in range(lo, hi):
        ri = i if ref.shape[0] > 1 else 0
        for j in range(rho):
            out[i, _NOUT + j] = state[i, j]  # the estimate at t_k, before y_k updates it
        for j in range(rho):
            if not used[j]:  # no term reads it (e.g. a bias-only network): skip the exp
                work[i, o_eta + j] = 0.0
                continue
            xin = state[i, o_xf + j] if wf > 0.0 else state[i, j]  # robust.regressor_filter
            work[i, o_eta + j] = p[_ALPHA] / (1.0 + np.exp(-p[_BETA] * xin)) + p[_EPS]  # (10)
        zz = 0.0
        for k in range(n_terms):
            zk = 1.0
            for j in range(rho):
                for _ in range(exps[k, j]):
                    zk *= work[i, o_eta + j]  # eq. (11)
            work[i, k] = zk
            zz += zk * zk
        f_hat = 0.0
        g_hat = 0.0
        for k in range(n_terms):
            f_hat += state[i, o_w1 + k] * work[i, k]
            g_hat += state[i, o_w2 + k] * work[i, k]
        if g_hat < p[_GMIN] and zz > 0.0:  # guard: project W2 onto W2^T z >= g_min
            corr = (p[_GMIN] - g_hat) / zz
            for k in range(n_terms):
                state[i, o_w2 + k] += corr * work[i, k]
            g_hat = p[_GMIN]
        g_div = max(g_hat, p[_GMIN])
        ke_hat = 0.0
        ke = 0.0
        e_norm2 = 0.0
        s = 0.0
        for j in range(rho):
            ke_hat += p[o_kc + j] * (ref[ri, j] - state[i, j])
            if j == 0:
                ej = ref[ri, 0] - y[i]
            else:
                ej = ref[ri, j] - (state[i, j] if p[_XHAT_E] > 0.0 else state[i, o_xi + j])
            ke += p[o_kc + j] * ej
            e_norm2 += ej * ej
            s += ej * p[o_p1b + j]
        r_rho = ref[ri, rho]
        u_main = (-f_hat + r_rho + ke_hat) / g_div  # eq. (25)
        ind = 0.0
        u_sup = 0.0
        if p[_SUP] > 0.0:
            e_norm = np.sqrt(e_norm2) if p[_FULLNORM] > 0.0 else abs(ref[ri, 0] - y[i])
            ind = min(max((e_norm - p[_A]) / (p[_ME] - p[_A]), 0.0), 1.0)  # eq. (38)
            if p[_PHI] > 0.0:
                direction = min(max(s / p[_PHI], -1.0), 1.0)
            else:
                direction = np.sign(s)
            u_s = direction * ((p[_FU] + abs(r_rho) + abs(ke)) / p[_GL] + abs(u_main))  # (37)
            u_sup = ind * u_s
        u_cmd = u_main + u_sup  # eq. (30)
        u = min(max(u_cmd, p[_UMIN]), p[_UMAX])
        # Model-free linear observer (same K_o, no f_hat/g_hat term) that gave the
        # supervisor its e above: e must not depend on the weights it is there to back up.
        xi_err = y[i] - state[i, o_xi]
        for j in range(rho - 1):
            state[i, o_xi + j] += dt * (state[i, o_xi + j + 1] + p[o_ko + j] * xi_err)
        state[i, o_xi + rho - 1] += dt * p[o_ko + rho - 1] * xi_err
        # Observer (15) and adaptive laws (17), forward Euler over one control period.
        y_err = y[i] - state[i, 0]
        xdot_last = f_hat + g_hat * u
        for j in range(rho - 1):
            state[i, j] += dt * (state[i, j + 1] + p[o_ko + j] * y_err)  # eq. (15), chain
        state[i, rho - 1] += dt * (xdot_last + p[o_ko + rho - 1] * y_err)  # eq. (15), last
        if wf > 0.0:  # regressor filter, driven by x_hat at t_k
            for j in range(rho):
                state[i, o_xf + j] += dt * wf * (out[i, _NOUT + j] - state[i, o_xf + j])
        # Robust modifications (RobustConfig): dead zone, normalization, e-modification.
        frozen = dz > 0.0 and abs(y_err) <= dz
        y_dz = y_err
        if dz > 0.0 and not frozen:
            y_dz = y_err - dz if y_err > 0.0 else y_err + dz
        inv_m2 = 1.0
        if p[_NU] > 0.0:
            inv_m2 = 1.0 / (1.0 + p[_NU] * zz * (1.0 + u * u))
        for k in range(n_terms):
            zk = work[i, k]
            w1k = state[i, o_w1 + k]
            w2k = state[i, o_w2 + k]
            if frozen:
                work[i, o_r2 + k] = 0.0
            else:
                # eq. (17), with the leakages of sigma- and e-modification
                work[i, o_r2 + k] = (
                    zk * u * y_dz * inv_m2 - p[_K2] * w2k - p[_EM2] * abs(y_dz) * w2k
                )
            if p[_EXBIAS] > 0.0 and k == bias:  # robust.exempt_bias: W1's bias, plain (17)
                work[i, o_r1 + k] = zk * y_err - p[_K1] * w1k
            elif frozen:
                work[i, o_r1 + k] = 0.0
            else:
                work[i, o_r1 + k] = zk * y_dz * inv_m2 - p[_K1] * w1k - p[_EM1] * abs(y_dz) * w1k
        projecting = _project(state, work, i, o_w1, o_r1, n_terms, p[_PM1], smooth, p[_PEPS])
        projecting = (
            _project(state, work, i, o_w2, o_r2, n_terms, p[_PM2], smooth, p[_PEPS]) or projecting
        )
        n1 = 0.0
        n2 = 0.0
        for k in range(n_terms):
            state[i, o_w1 + k] += dt * p[_G1] * work[i, o_r1 + k]  # eq. (17)
            state[i, o_w2 + k] += dt * p[_G2] * work[i, o_r2 + k]  # eq. (17)
        projecting = _clip_ball(state, i, o_w1, n_terms, p[_PM1]) or projecting
        projecting = _clip_ball(state, i, o_w2, n_terms, p[_PM2]) or projecting
        for k in range(n_terms):
            n1 += state[i, o_w1 + k] * state[i, o_w1 + k]
            n2 += state[i, o_w2 + k] * state[i, o_w2 + k]
        out[i, 0] = u
        out[i, 1] = 1.0 if u != u_cmd else 0.0
        out[i, 2] = u_main
        out[i, 3] = u_sup
        out[i, 4] = ind
        out[i, 5] = f_hat
        out[i, 6] = g_hat
        out[i, 7] = np.sqrt(n1)
        out[i, 8] = np.sqrt(n2)
        out[i, 9] = 0.0 if frozen else 1.0
        out[i, 10] = 1.0 if projecting else 0.0
        if not (np.isfinite(u_cmd) and np.isfinite(n1) and np.isfinite(n2)):
            finite = False
        for j in range(rho):
            if not (
                np.isfinite(state[i, j])
                and np.isfinite(state[i, o_xi + j])
                and np.isfinite(state[i, o_xf + j])
            ):
                finite = False
    return finite


@numba.njit(cache=True)
def _step_rows(y, ref, args, lo, hi):  # pragma: no cover - compiled
    """:func:`_step` of rows ``lo:hi`` (the kernel of :meth:`RHONNController.kernel_args`)."""
    state, p, exps, used, work, out = args
    return _step(y, ref, state, p, exps, used, work, out, lo, hi)


class RHONNController(ControllerBase):
    """Model-free output-feedback controller of the paper, for any relative degree.

    Parameters
    ----------
    config : RHONNControllerConfig
    relative_degree : int
        rho, the length of the observer state; the gains must have this length.
    dt : float
        Control period [s]; the observer and weights are integrated at this period.
    u_limits : (float, float)
        Input range used when ``config.u_min``/``u_max`` are unset.
    nsim : int
        Number of simulations driven in lockstep (leading axis of the state).

    Raises
    ------
    ValueError
        Naming the setting: rho < 1, gains of the wrong length or not Hurwitz, an
        observer unstable when sampled at ``dt`` (the sampled nominal loop of
        :func:`~rhonn_mj.control.normal_form.check_sampled_loop`, weights at their
        start: f_hat = 0, g_hat = g_init), negative adaptation gains or leakage, bad
        supervisor bounds or limits.
    """

    kind = "rhonn"
    Config = RHONNControllerConfig
    needs_truth = False
    nominal_gain = "g_init"  # the setting that holds its prior of g (initial W2^T z)

    def __init__(
        self,
        config: RHONNControllerConfig,
        *,
        relative_degree: int,
        dt: float,
        u_limits: tuple[float, float] = (-np.inf, np.inf),
        nsim: int = 1,
    ) -> None:
        rho = self._init_common(config, relative_degree, dt, nsim)

        k_obs, k_ctrl = observer_gain(config, rho), control_gain(config, rho)
        for name in ("gamma1", "gamma2", "kappa1", "kappa2"):
            check_nonneg(getattr(config, name), f"controller.{name}")
        if not config.g_min > 0:
            raise ValueError(f"controller.g_min must be > 0, got {config.g_min}")
        if not (np.isfinite(config.g_init) and config.g_init >= config.g_min):
            raise ValueError(
                f"controller.g_init must be finite and >= controller.g_min ({config.g_min}), "
                f"got {config.g_init}"
            )
        u_min, u_max = input_limits(config, u_limits)

        net = config.rhonn
        if not (net.alpha > 0 and net.beta > 0):
            raise ValueError(
                f"controller.rhonn.alpha and beta must be > 0 (eq. 10), got {net.alpha}, {net.beta}"
            )
        rob = config.robust
        n_in = rho
        if rob.regressor_states is not None:
            n_in = rob.regressor_states
            if not (isinstance(n_in, int) and 1 <= n_in <= rho):
                raise ValueError(
                    f"controller.robust.regressor_states must be an integer in 1..{rho} (the "
                    f"observer states that feed the regressor) or null, got {n_in!r}"
                )
        if net.terms is not None:
            try:
                exps = np.asarray(net.terms, dtype=np.int64)
            except (TypeError, ValueError):
                exps = np.zeros((0, 0), dtype=np.int64)  # ragged or not integers
            if exps.ndim != 2 or exps.shape[1] != rho or exps.shape[0] < 1 or np.any(exps < 0):
                raise ValueError(
                    f"controller.rhonn.terms must be a non-empty list of rows of {rho} "
                    f"non-negative integer exponents, got {net.terms!r}"
                )
            if np.any(exps[:, n_in:] != 0):
                raise ValueError(
                    f"controller.robust.regressor_states = {n_in}: controller.rhonn.terms "
                    f"uses observer states beyond the first {n_in}"
                )
        else:
            head = monomial_exponents(n_in, net.order, bias=net.bias)
            exps = np.concatenate([head, np.zeros((head.shape[0], rho - n_in), np.int64)], 1)
        self.exponents = exps

        self._check_robust(rob, exps, net)
        bias_rows = np.flatnonzero(~exps.any(axis=1))
        self.bias_index = int(bias_rows[0]) if bias_rows.size else -1
        self.dead_zone = self._dead_zone_width(rob, k_obs)
        # The observer (15) and law (25) with the weights frozen at their start, f_hat = 0
        # and g_hat = g_init, must be stable as sampled (HGO-FL's and ADRC's check).
        observer, control = gain_settings(config)
        check_sampled_loop(
            k_obs,
            k_ctrl,
            config.g_init,
            self.dt,
            observer=observer,
            control=control,
            nominal="controller.g_init",
        )

        sup = config.supervisor
        p1b = np.zeros(rho)
        # The bounds are checked whether or not the supervisor is on: a preset that
        # states them states them for when it is switched on.
        check_nonneg(sup.f_upper, "controller.supervisor.f_upper")
        check_positive(sup.g_lower, "controller.supervisor.g_lower")
        if sup.enabled:
            if not 0 <= sup.a < sup.m_e:
                raise ValueError(
                    "controller.supervisor.a must satisfy 0 <= a < m_e (eq. 38), got "
                    f"a={sup.a}, m_e={sup.m_e}"
                )
            check_nonneg(sup.boundary_layer, "controller.supervisor.boundary_layer")
            if sup.estimate not in ("model_free", "rhonn"):
                raise ValueError(
                    "controller.supervisor.estimate must be 'model_free' or 'rhonn', got "
                    f"{sup.estimate!r}"
                )
            if sup.norm not in ("output", "full"):
                raise ValueError(
                    f"controller.supervisor.norm must be 'output' or 'full', got {sup.norm!r}"
                )
            _, b, _ = brunovsky(rho)
            q1 = np.diag([k_ctrl[0]] + [1.0] * (rho - 1)) if sup.q1 is None else sup.q1
            self.p1 = lyapunov_p1(k_ctrl, q1)  # eq. (35)
            p1b = self.p1 @ b
            p1b = p1b / np.linalg.norm(p1b)  # boundary layer in units of e (supervisor.py)
        self.k_obs, self.k_ctrl = k_obs, k_ctrl

        scalars = np.zeros(_NSCALAR)
        scalars[[_DT, _ALPHA, _BETA, _EPS]] = self.dt, net.alpha, net.beta, net.eps
        scalars[[_G1, _G2, _K1, _K2]] = config.gamma1, config.gamma2, config.kappa1, config.kappa2
        scalars[[_GMIN, _UMIN, _UMAX]] = config.g_min, u_min, u_max
        scalars[[_SUP, _FU, _GL, _ME, _A, _PHI, _FULLNORM, _XHAT_E]] = (
            float(sup.enabled),
            sup.f_upper,
            sup.g_lower,
            sup.m_e,
            sup.a,
            sup.boundary_layer,
            float(sup.norm == "full"),
            float(sup.estimate == "rhonn"),
        )
        scalars[[_DZ, _EXBIAS, _PM1, _PM2, _PSMOOTH, _PEPS, _NU, _WF, _EM1, _EM2, _BIAS]] = (
            self.dead_zone,
            float(rob.exempt_bias),
            0.0 if rob.projection_w1 is None else rob.projection_w1,
            0.0 if rob.projection_w2 is None else rob.projection_w2,
            float(rob.projection == "smooth"),
            rob.projection_tolerance,
            rob.normalization,
            rob.regressor_filter,
            rob.e_mod1,
            rob.e_mod2,
            float(self.bias_index),
        )
        self._params = np.concatenate([scalars, k_obs, k_ctrl, p1b])
        self.u_limits = (float(u_min), float(u_max))

        n_terms = exps.shape[0]
        self._state = np.zeros((self.nsim, 3 * rho + 2 * n_terms))
        self._used = exps.any(axis=0)  # states some term of z reads: no exp for the others
        self._work = np.zeros((self.nsim, 3 * n_terms + rho))
        self._init_outputs(_SIGNALS + state_estimates(rho))
        self.reset()
        # Compile (or load from numba's cache) now, not inside the first control step.
        _step(
            self._y.copy(),
            np.zeros((1, rho + 1)),
            self._state.copy(),
            self._params,
            self.exponents,
            self._used,
            self._work,
            self.outputs.copy(),
            0,
            self.nsim,
        )

    def _dead_zone_width(self, rob: RobustConfig, k_obs: np.ndarray) -> float:
        """The dead zone's width: ``robust.dead_zone``, or sized from the sensor when
        ``robust.dead_zone_margin`` is set (:func:`.dead_zone.sensor_dead_zone`, with
        W1's bias weight in the observer when it adapts inside the dead zone)."""
        if rob.dead_zone_margin is None:
            return float(rob.dead_zone)
        bias_gain = 0.0
        if rob.exempt_bias and self.bias_index >= 0:  # the bias term of z is 1: Gamma1 z_0^2
            bias_gain = self.config.gamma1
        try:
            width = sensor_dead_zone(
                k_obs,
                bias_gain,
                self.dt,
                quantization=rob.sensor_quantization,
                noise_std=rob.sensor_noise_std,
                margin=rob.dead_zone_margin,
            )
        except UnstableObserverError as err:
            gains = (
                "controller.observer_bandwidth"
                if self.config.observer_bandwidth is not None
                else "controller.observer_gain"
            )
            if bias_gain > 0:
                gains += " with controller.gamma1"
            raise ValueError(
                f"controller.robust.dead_zone_margin: the observer ({gains}) is unstable "
                f"when sampled at sim.control_period = {self.dt:g} s ({err}), so no dead "
                "zone can be sized from it"
            ) from None
        if not np.isfinite(width):
            raise ValueError(f"controller.robust.dead_zone_margin: the sized width is {width}")
        return width

    def _check_robust(self, rob: RobustConfig, exps: np.ndarray, net: RegressorConfig) -> None:
        """ValueError naming the setting for a bad :class:`RobustConfig`."""
        check_nonneg(rob.dead_zone, "controller.robust.dead_zone")
        check_nonneg(rob.sensor_quantization, "controller.robust.sensor_quantization")
        check_nonneg(rob.sensor_noise_std, "controller.robust.sensor_noise_std")
        if rob.dead_zone_margin is not None:
            check_positive(rob.dead_zone_margin, "controller.robust.dead_zone_margin")
            if rob.dead_zone > 0:
                raise ValueError(
                    f"controller.robust.dead_zone = {rob.dead_zone} and "
                    f"controller.robust.dead_zone_margin = {rob.dead_zone_margin} are both "
                    "set: give the width (and controller.robust.dead_zone_margin=null), or "
                    "the margin that sizes it from the sensor, not both"
                )
        check_nonneg(rob.normalization, "controller.robust.normalization")
        check_nonneg(rob.e_mod1, "controller.robust.e_mod1")
        check_nonneg(rob.e_mod2, "controller.robust.e_mod2")
        check_nonneg(rob.regressor_filter, "controller.robust.regressor_filter")
        if rob.regressor_filter * self.dt > 1.0:
            raise ValueError(
                "controller.robust.regressor_filter must be <= 1 / sim.control_period "
                f"({1.0 / self.dt:g} rad/s; forward Euler of the filter), got "
                f"{rob.regressor_filter}"
            )
        if rob.projection not in ("ball", "smooth"):
            raise ValueError(
                f"controller.robust.projection must be 'ball' or 'smooth', got {rob.projection!r}"
            )
        check_positive(rob.projection_tolerance, "controller.robust.projection_tolerance")
        for name in ("projection_w1", "projection_w2"):
            radius = getattr(rob, name)
            if radius is not None:
                check_positive(radius, f"controller.robust.{name}")
        if rob.projection_w2 is not None:
            z0 = regressor(np.zeros(self.rho), exps, alpha=net.alpha, beta=net.beta, eps=net.eps)
            zz = float(z0 @ z0)
            w2_norm = self.config.g_init / np.sqrt(zz) if zz > 0 else np.inf
            if not w2_norm <= rob.projection_w2:
                raise ValueError(
                    f"controller.robust.projection_w2 = {rob.projection_w2}: the initial W2 "
                    f"(|W2(0)| = controller.g_init / |z(0)| = {w2_norm:.6g}) lies outside the "
                    "projection ball |W2| <= projection_w2; raise projection_w2 or lower "
                    "controller.g_init"
                )

    @property
    def n_terms(self) -> int:
        """L, the number of high-order terms in the regressor."""
        return int(self.exponents.shape[0])

    @property
    def x_hat(self) -> np.ndarray:
        """(nsim, rho) observer state (a view)."""
        return self._state[:, : self.rho]

    @property
    def w1(self) -> np.ndarray:
        """(nsim, L) weights of the estimate of f (a view)."""
        return self._state[:, self.rho : self.rho + self.n_terms]

    @property
    def w2(self) -> np.ndarray:
        """(nsim, L) weights of the estimate of g (a view)."""
        return self._state[:, self.rho + self.n_terms : self.rho + 2 * self.n_terms]

    @property
    def x_supervisor(self) -> np.ndarray:
        """(nsim, rho) model-free state estimate xi that gives the supervisor its e (a view)."""
        return self._state[:, self.rho + 2 * self.n_terms : 2 * self.rho + 2 * self.n_terms]

    @property
    def x_filter(self) -> np.ndarray:
        """(nsim, rho) low-pass filtered observer states feeding the regressor (a view;
        used when ``robust.regressor_filter > 0``)."""
        return self._state[:, 2 * self.rho + 2 * self.n_terms :]

    def reset(self) -> None:
        """Observer at zero, W1 = 0, W2 such that ``W2^T z(0) = g_init``."""
        self._state[:] = 0.0
        net = self.config.rhonn
        z0 = regressor(
            np.zeros(self.rho), self.exponents, alpha=net.alpha, beta=net.beta, eps=net.eps
        )
        zz = float(z0 @ z0)
        if zz == 0.0:
            raise ValueError(
                "controller.rhonn: the regressor is zero at x_hat = 0, so no initial W2 gives "
                "W2^T z = g_init; add a bias term or change eps"
            )
        self.w2[:] = self.config.g_init * z0 / zz
        self.outputs[:] = 0.0

    def _kernel(self, y: np.ndarray, reference: np.ndarray) -> bool:
        return _step(
            y,
            reference,
            self._state,
            self._params,
            self.exponents,
            self._used,
            self._work,
            self.outputs,
            0,
            self.nsim,
        )

    def kernel_args(self):
        """``(kernel, args)`` for a compiled loop (:meth:`ControllerBase.kernel_args`)."""
        args = (self._state, self._params, self.exponents, self._used, self._work, self.outputs)
        return _step_rows, args


def _ball(w: np.ndarray, radius: float | None) -> tuple[np.ndarray, bool]:
    """Orthogonal projection of ``w`` onto ``|w| <= radius`` (no-op for None)."""
    if radius is None or np.linalg.norm(w) <= radius:
        return w, False
    return w * (radius / np.linalg.norm(w)), True


def _smooth_projection(w, rate, radius, eps) -> tuple[np.ndarray, bool]:
    """The Lavretsky-Wise projection operator on the update direction ``rate`` of ``w``:
    ``f(w) = ((1 + eps)|w|^2 - M^2) / (eps M^2)``; where ``f > 0`` and the rate points
    outwards, its component along ``grad f`` (along w) is removed in proportion to
    ``min(f, 1)``."""
    f = ((1.0 + eps) * (w @ w) - radius**2) / (eps * radius**2)
    if f > 0 and w @ rate > 0:
        return rate - min(f, 1.0) * (w @ rate) / (w @ w) * w, True
    return rate, False


def reference_step(
    ctrl: RHONNController, y: np.ndarray | float, reference: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """One step of ``ctrl`` in plain numpy, in vector form, leaving ``ctrl`` untouched.

    The reference of the compiled :func:`_step` (eq. 9-11, 15, 17, 25, 30, 37, 38, the
    guard and every :class:`RobustConfig` modification), built from the numpy functions
    of :mod:`~rhonn_mj.control.rhonn.regressor` and :mod:`~rhonn_mj.control.rhonn.supervisor`.
    Returns ``(state, outputs)``: the controller state after the step and the row of
    :attr:`RHONNController.outputs` of every simulation.
    """
    cfg, net, sup, rob = ctrl.config, ctrl.config.rhonn, ctrl.config.supervisor, ctrl.config.robust
    rho, n, dt = ctrl.rho, ctrl.n_terms, ctrl.dt
    a_mat, b_vec, c_vec = brunovsky(rho)
    u_min, u_max = ctrl.u_limits
    state = ctrl._state.copy()
    outputs = np.zeros_like(ctrl.outputs)
    ys = np.broadcast_to(np.asarray(y, dtype=float), (ctrl.nsim,))
    refs = np.broadcast_to(np.atleast_2d(reference), (ctrl.nsim, rho + 1))
    for i in range(ctrl.nsim):
        x_hat = state[i, :rho].copy()
        w1 = state[i, rho : rho + n].copy()
        w2 = state[i, rho + n : rho + 2 * n].copy()
        xi = state[i, rho + 2 * n : 2 * rho + 2 * n].copy()
        x_f = state[i, 2 * rho + 2 * n :].copy()
        r, yi = refs[i], float(ys[i])
        x_in = x_f if rob.regressor_filter > 0 else x_hat  # robust.regressor_filter
        z = regressor(x_in, ctrl.exponents, alpha=net.alpha, beta=net.beta, eps=net.eps)
        f_hat, g_hat = w1 @ z, w2 @ z
        if g_hat < cfg.g_min and z @ z > 0:  # guard (deviation)
            w2 = w2 + (cfg.g_min - g_hat) / (z @ z) * z
            g_hat = cfg.g_min
        e_hat = r[:rho] - x_hat
        u_main = (-f_hat + r[rho] + ctrl.k_ctrl @ e_hat) / max(g_hat, cfg.g_min)  # eq. (25)
        ind = u_sup = 0.0
        if sup.enabled:
            e = r[:rho] - (x_hat if sup.estimate == "rhonn" else xi)
            e[0] = r[0] - yi
            e_norm = np.linalg.norm(e) if sup.norm == "full" else abs(e[0])
            ind = float(indicator(e_norm, sup.a, sup.m_e))  # eq. (38)
            u_sup = ind * float(
                supervisory_control(
                    e,
                    u_main,
                    r[rho],
                    p1=ctrl.p1,
                    k_ctrl=ctrl.k_ctrl,
                    f_upper=sup.f_upper,
                    g_lower=sup.g_lower,
                    boundary_layer=sup.boundary_layer,
                )
            )  # eq. (37)
        u_cmd = u_main + u_sup  # eq. (30)
        u = min(max(u_cmd, u_min), u_max)
        xi = xi + dt * (a_mat @ xi + ctrl.k_obs * (yi - xi[0]))  # model-free observer
        y_err = yi - c_vec @ x_hat
        x_next = x_hat + dt * (a_mat @ x_hat + b_vec * (f_hat + g_hat * u) + ctrl.k_obs * y_err)
        if rob.regressor_filter > 0:
            x_f = x_f + dt * rob.regressor_filter * (x_hat - x_f)
        # Robust modifications of eq. (17).
        delta = ctrl.dead_zone  # robust.dead_zone, or sized from the sensor
        frozen = delta > 0 and abs(y_err) <= delta
        y_dz = y_err - delta * np.sign(y_err) if delta > 0 else y_err
        m2 = 1.0 + rob.normalization * (z @ z) * (1.0 + u * u)
        robust = np.ones(n, dtype=bool)  # the entries of W1 the modifications act on
        if rob.exempt_bias and ctrl.bias_index >= 0:
            robust[ctrl.bias_index] = False
        ya = np.where(robust, y_dz, y_err)
        rate1 = z * ya * np.where(robust, 1.0 / m2, 1.0) - cfg.kappa1 * w1
        rate1 = rate1 - np.where(robust, rob.e_mod1, 0.0) * np.abs(ya) * w1
        rate2 = z * u * y_dz / m2 - cfg.kappa2 * w2 - rob.e_mod2 * abs(y_dz) * w2
        if frozen:  # inside the dead zone: no gradient, no leakage
            rate1 = np.where(robust, 0.0, rate1)
            rate2 = np.zeros(n)
        projecting = False
        if rob.projection == "smooth":
            if rob.projection_w1 is not None:
                rate1, hit = _smooth_projection(
                    w1, rate1, rob.projection_w1, rob.projection_tolerance
                )
                projecting |= hit
            if rob.projection_w2 is not None:
                rate2, hit = _smooth_projection(
                    w2, rate2, rob.projection_w2, rob.projection_tolerance
                )
                projecting |= hit
        w1, hit1 = _ball(w1 + dt * cfg.gamma1 * rate1, rob.projection_w1)
        w2, hit2 = _ball(w2 + dt * cfg.gamma2 * rate2, rob.projection_w2)
        state[i] = np.concatenate([x_next, w1, w2, xi, x_f])
        outputs[i, :_NOUT] = (
            u,
            float(u != u_cmd),
            u_main,
            u_sup,
            ind,
            f_hat,
            g_hat,
            np.linalg.norm(w1),
            np.linalg.norm(w2),
            float(not frozen),
            float(projecting or hit1 or hit2),
        )
        outputs[i, _NOUT:] = x_hat
    return state, outputs
