"""The RHONN regressor: sigmoids (eq. 10) and their high-order products (eq. 11).

The recurrent high-order neural network of the paper (eq. 8-13) approximates the
unknown f and g of the normal form as ``W1^T z`` and ``W2^T z`` (eq. 15), with::

    S(l)  = alpha / (1 + exp(-beta l)) + eps                       # eq. (10)
    eta   = [S(x_hat_1), ..., S(x_hat_rho)]                        # eq. (9)
    z_k   = prod_j eta_j ** d_j(k),  k = 1..L                      # eq. (11)

The exponents ``d_j(k)`` are an (L, rho) integer matrix; :func:`monomial_exponents`
builds the usual choice, every product of the sigmoids up to a total order, with the
constant (bias) term if asked.

Deviation from eq. (9): the paper also feeds ``S(u)`` into eta. The control law (25)
needs z before u is known, so a regressor containing the current u would make (25)
an implicit equation; this suite feeds the observer states only.

These numpy functions are the reference implementation; the controller evaluates the
same expressions inside its compiled step (see :mod:`rhonn_mj.control.rhonn.controller`).
"""

from __future__ import annotations

import itertools

import numpy as np

__all__ = ["sigmoid", "monomial_exponents", "regressor"]


def sigmoid(x: np.ndarray, alpha: float = 1.0, beta: float = 1.0, eps: float = 0.0) -> np.ndarray:
    """``S(x) = alpha / (1 + exp(-beta x)) + eps`` (eq. 10).

    alpha = beta = 1, eps = 0 is the logistic function; alpha = beta = 2, eps = -1 is tanh.
    """
    return alpha / (1.0 + np.exp(-beta * np.asarray(x, dtype=float))) + eps  # eq. (10)


def monomial_exponents(n_inputs: int, order: int, *, bias: bool = True) -> np.ndarray:
    """Exponents of every product of ``n_inputs`` sigmoids of total degree 1..order.

    Returns an (L, n_inputs) int array, the ``d_j(k)`` of eq. (11); with ``bias`` the
    first row is all zeros (the constant term z_1 = 1). Rows are ordered by degree,
    then lexicographically, e.g. n_inputs=2, order=2, bias=True gives
    ``1, s1, s2, s1^2, s1 s2, s2^2``.
    """
    if n_inputs < 1:
        raise ValueError(f"n_inputs must be >= 1, got {n_inputs}")
    if order < 1:
        raise ValueError(f"controller.rhonn.order must be >= 1, got {order}")
    rows = [np.zeros(n_inputs, dtype=np.int64)] if bias else []
    for degree in range(1, order + 1):
        for combo in itertools.combinations_with_replacement(range(n_inputs), degree):
            row = np.zeros(n_inputs, dtype=np.int64)
            for j in combo:
                row[j] += 1
            rows.append(row)
    return np.array(rows, dtype=np.int64)


def regressor(
    x_hat: np.ndarray,
    exponents: np.ndarray,
    *,
    alpha: float = 1.0,
    beta: float = 1.0,
    eps: float = 0.0,
) -> np.ndarray:
    """High-order regressor ``z`` of eq. (11) for observer states ``x_hat``.

    Parameters
    ----------
    x_hat : (..., rho) observer states
    exponents : (L, rho) non-negative integer exponents ``d_j(k)``

    Returns
    -------
    z : (..., L)
    """
    eta = sigmoid(x_hat, alpha, beta, eps)  # eq. (9)
    return np.prod(eta[..., None, :] ** exponents, axis=-1)  # eq. (11)
