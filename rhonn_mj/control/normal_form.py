"""Normal-form matrices of a relative-degree-rho chain of integrators, and gain checks.

The plant in normal form (paper eq. 6, 14) is::

    x' = A x + B (f(x) + g(x) u),   y = C^T x

with (A, B, C) the Brunovsky triple of size rho. Both the observer gain K_o (eq. 15)
and the controller gain K_c (eq. 25) must make a matrix built from this triple
Hurwitz; this module builds the matrices and checks that, with an error that shows
the eigenvalues.

Hurwitz is not enough once the observer runs as one forward-Euler step per control
period: :func:`check_sampled_loop` checks the sampled nominal loop (the chain
``y^(rho) = b0 u`` discretized exactly, the Euler observer and the control law), the one
check every observer-based controller here (RHONN, HGO-FL, ADRC) makes before the first
step.
"""

from __future__ import annotations

from math import comb, factorial

import numpy as np

__all__ = [
    "brunovsky",
    "observer_matrix",
    "tracking_error_matrix",
    "check_hurwitz",
    "control_gain_at",
    "observer_gain_at",
    "chain_zoh",
    "sampled_nominal_loop",
    "check_sampled_loop",
]


def brunovsky(rho: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return the Brunovsky triple (A, B, C) of eq. (14).

    A is (rho, rho) with ones on the superdiagonal, B = e_rho and C = e_1, both (rho,).
    """
    if rho < 1:
        raise ValueError(f"relative degree rho must be >= 1, got {rho}")
    a = np.eye(rho, k=1)
    b = np.zeros(rho)
    b[-1] = 1.0
    c = np.zeros(rho)
    c[0] = 1.0
    return a, b, c


def observer_matrix(k_obs: np.ndarray) -> np.ndarray:
    """A_bar = A - K_o C^T, the observation-error matrix of eq. (16)."""
    a, _, c = brunovsky(len(k_obs))
    return a - np.outer(k_obs, c)


def tracking_error_matrix(k_ctrl: np.ndarray) -> np.ndarray:
    """Lambda = A - B K_c^T, the companion matrix of the tracking error (eq. 26, 33).

    With e = x_d - x and the ideal control u*, ``e^(rho) = -K_c^T e``, so the
    characteristic polynomial is ``s^rho + k_rho s^(rho-1) + ... + k_1``:
    ``K_c[i]`` multiplies the i-th derivative of the error.
    """
    a, b, _ = brunovsky(len(k_ctrl))
    return a - np.outer(b, k_ctrl)


def check_hurwitz(matrix: np.ndarray, *, setting: str) -> np.ndarray:
    """Raise ValueError naming ``setting`` unless every eigenvalue has negative real part.

    Returns the eigenvalues.
    """
    eig = np.linalg.eigvals(matrix)
    if not np.all(np.isfinite(eig)) or np.any(eig.real >= 0.0):
        shown = ", ".join(f"{complex(v):.4g}" for v in eig)
        raise ValueError(
            f"{setting}: gains must make the error dynamics Hurwitz (all eigenvalues with "
            f"negative real part); eigenvalues are [{shown}]"
        )
    return eig


def control_gain_at(rho: int, omega: float) -> np.ndarray:
    """K_c with every tracking-error pole at ``-omega``: ``(s + omega)^rho``.

    ``K_c[i] = C(rho, i) omega^(rho - i)``, the coefficient of ``s^i`` (the convention of
    :func:`tracking_error_matrix`); e.g. rho = 2: ``[omega^2, 2 omega]``.
    """
    return np.array([comb(rho, i) * omega ** (rho - i) for i in range(rho)], dtype=float)


def observer_gain_at(n: int, omega: float) -> np.ndarray:
    """Gain of an n-state chain observer with every pole at ``-omega``: ``(s + omega)^n``.

    ``L[j] = C(n, j + 1) omega^(j + 1)`` (the convention of :func:`observer_matrix`);
    e.g. n = 3 (an extended-state observer of a rho = 2 plant):
    ``[3 omega, 3 omega^2, omega^3]`` (Gao 2003).
    """
    return np.array([comb(n, j + 1) * omega ** (j + 1) for j in range(n)], dtype=float)


def chain_zoh(rho: int, b0: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Zero-order-hold discretization ``(Phi, Gamma)`` of the chain ``y^(rho) = b0 u``
    (eq. 14 with g = b0) at period ``dt``.

    A is nilpotent, so the exponential series ends: ``Phi = sum_k A^k dt^k / k!`` and
    ``Gamma = b0 sum_k A^k dt^(k+1) / (k+1)! B``, both exact (``Phi[i, j] = dt^(j-i) /
    (j-i)!``, ``Gamma[i] = b0 dt^(rho-i) / (rho-i)!``), no scipy needed.
    """
    a, b, _ = brunovsky(rho)
    phi = np.zeros((rho, rho))
    gam = np.zeros(rho)
    power = np.eye(rho)
    for k in range(rho + 1):
        phi += power * dt**k / factorial(k)
        gam += b0 * (power @ b) * dt ** (k + 1) / factorial(k + 1)
        power = power @ a
    return phi, gam


def sampled_nominal_loop(k_obs: np.ndarray, k_ctrl: np.ndarray, b0: float, dt: float) -> np.ndarray:
    """Transition matrix of the sampled nominal loop, state ``[x (rho), z (n)]``.

    The plant is the nominal chain ``y^(rho) = b0 u`` discretized exactly with zero-order
    hold (:func:`chain_zoh`); the observer ``z' = A z + B b0 u + L (y - z_1)`` of ``n``
    states (``n = rho``: the observer (15) of the RHONN and HGO-FL with their nominal
    model, ``n = rho + 1``: ADRC's extended-state observer, whose last state F enters
    the control) takes one forward-Euler step of ``dt`` per sample; the control law is
    ``u = -(K_c^T z[:rho] + z[rho]) / b0`` (the last term only for n = rho + 1), at zero
    reference and unsaturated. ``L = k_obs`` (n,), ``K_c = k_ctrl`` (rho,).
    """
    k_obs = np.asarray(k_obs, dtype=float)
    k_ctrl = np.asarray(k_ctrl, dtype=float)
    rho, n = k_ctrl.size, k_obs.size
    if n not in (rho, rho + 1):
        raise ValueError(f"the observer has {n} states; rho = {rho} or rho + 1 expected")
    phi, gam = chain_zoh(rho, b0, dt)
    a = np.eye(n, k=1)
    b = np.zeros(n)
    b[rho - 1] = b0
    c = np.zeros(n)
    c[0] = 1.0
    a_obs = np.eye(n) + dt * (a - np.outer(k_obs, c))
    k_u = -np.concatenate([k_ctrl, np.ones(n - rho)]) / b0
    m = np.zeros((rho + n, rho + n))
    m[:rho, :rho] = phi
    m[:rho, rho:] = np.outer(gam, k_u)
    m[rho:, 0] = dt * k_obs
    m[rho:, rho:] = a_obs + dt * np.outer(b, k_u)
    return m


def check_sampled_loop(
    k_obs: np.ndarray,
    k_ctrl: np.ndarray,
    b0: float,
    dt: float,
    *,
    observer: str,
    control: str,
    nominal: str,
) -> float:
    """Raise ValueError unless the sampled nominal loop (:func:`sampled_nominal_loop`)
    and the Euler-sampled observer on its own are stable (spectral radius < 1).

    ``observer``, ``control``: the settings of the observer and control gains, named in
    the one-line error (the observer's first: it is what the sampling breaks first;
    poles at -200 rad/s under Euler at dt = 20 ms give ``|1 - 200 dt| = 3``);
    ``nominal``: the setting of ``b0``, named if the loop is not finite with it (a b0
    so small that the control ``.../b0`` overflows). Returns the loop's spectral radius.
    """
    k_obs = np.asarray(k_obs, dtype=float)
    n = k_obs.size
    c = np.zeros(n)
    c[0] = 1.0
    alone = np.eye(n) + dt * (np.eye(n, k=1) - np.outer(k_obs, c))
    r_obs = float(np.max(np.abs(np.linalg.eigvals(alone))))
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        loop = sampled_nominal_loop(k_obs, k_ctrl, b0, dt)
    if not np.all(np.isfinite(loop)):
        raise ValueError(
            f"{nominal} = {b0!r}: the sampled nominal loop is not finite with it (the "
            f"control divides by {nominal}); raise {nominal}"
        )
    radius = float(np.max(np.abs(np.linalg.eigvals(loop))))
    if not (r_obs < 1.0 and radius < 1.0):
        what = (
            f"the forward-Euler observer alone (spectral radius {r_obs:.4g} >= 1)"
            if not r_obs < 1.0
            else f"the sampled nominal loop (spectral radius {radius:.4g} >= 1)"
        )
        fastest = float(np.max(np.abs(np.linalg.eigvals(np.eye(n, k=1) - np.outer(k_obs, c)))))
        raise ValueError(
            f"{observer}: unstable when sampled at sim.control_period = {dt:g} s: {what}, "
            f"fastest observer pole x dt = {fastest * dt:.3g}; lower {observer} (or "
            f"{control}) or sim.control_period"
        )
    return radius
