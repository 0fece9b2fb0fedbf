"""Normal-form matrices of a relative-degree-rho chain of integrators, and gain checks.

The plant in normal form (paper eq. 6, 14) is::

    x' = A x + B (f(x) + g(x) u),   y = C^T x

with (A, B, C) the Brunovsky triple of size rho. Both the observer gain K_o (eq. 15)
and the controller gain K_c (eq. 25) must make a matrix built from this triple
Hurwitz; this module builds the matrices and checks that, with an error that shows
the eigenvalues.
"""

from __future__ import annotations

from math import comb

import numpy as np

__all__ = [
    "brunovsky",
    "observer_matrix",
    "tracking_error_matrix",
    "check_hurwitz",
    "control_gain_at",
    "observer_gain_at",
    "chain_zoh",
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
    (eq. 14 with g = b0) at period ``dt``, by scipy's ``cont2discrete``."""
    import scipy.signal

    a, b, c = brunovsky(rho)
    phi, gam, *_ = scipy.signal.cont2discrete(
        (a, b0 * b[:, None], c[None, :], np.zeros((1, 1))), dt, method="zoh"
    )
    return phi, gam[:, 0]
