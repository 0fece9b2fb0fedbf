"""Reference trajectories y_d with analytic derivatives up to the relative degree.

The control law (25) needs ``x_d = [y_d, y_d', ..., y_d^(rho-1)]`` and ``y_d^(rho)``.
Every reference here evaluates all of them exactly, vectorized over a time grid:
``reference(t, rho)`` returns a (len(t), rho + 1) array. Since a reference depends on
time only, the loop evaluates it once for the whole run before it starts.

- ``sine``: ``A sin(w t + phi) + offset``, ``w = 2 pi frequency``; the n-th derivative is
  ``A w^n sin(w t + phi + n pi / 2)``.
- ``multisine``: a sum of such components.
- ``steps``: smooth steps from ``initial``, each moving the output by a given amount
  over a given duration with the polynomial "smoothstep" of degree 2 rho + 1, whose
  derivatives 1..rho vanish at both ends, so ``y_d^(rho)`` exists and is continuous.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from math import comb

import numpy as np
from numpy.polynomial import Polynomial

__all__ = ["SineComponent", "SmoothStep", "ReferenceConfig", "make_reference", "smoothstep"]


@dataclass
class SineComponent:
    """``amplitude * sin(2 pi frequency t + phase)``; frequency in Hz, phase in rad."""

    amplitude: float = 1.0
    frequency: float = 1.0 / (2.0 * np.pi)
    phase: float = 0.0


@dataclass
class SmoothStep:
    """A move of ``height`` starting at ``t_start`` [s] and lasting ``duration`` [s]."""

    t_start: float = 1.0
    duration: float = 1.0
    height: float = 1.0


@dataclass
class ReferenceConfig:
    """Settings of the reference; ``kind`` selects which of the other fields are used.

    ``sine`` uses amplitude/frequency/phase; ``multisine`` uses ``components``;
    ``steps`` uses ``initial`` and ``steps``. ``offset`` is added to every kind.
    """

    kind: str = "sine"
    amplitude: float = 1.0
    frequency: float = 1.0 / (2.0 * np.pi)
    phase: float = 0.0
    offset: float = 0.0
    components: list[SineComponent] = field(default_factory=list)
    initial: float = 0.0
    steps: list[SmoothStep] = field(default_factory=list)


def _sines(t: np.ndarray, rho: int, components) -> np.ndarray:
    out = np.zeros((t.size, rho + 1))
    for c in components:
        w = 2.0 * np.pi * c.frequency
        for n in range(rho + 1):
            out[:, n] += c.amplitude * w**n * np.sin(w * t + c.phase + n * np.pi / 2)
    return out


def smoothstep(order: int) -> Polynomial:
    """The polynomial S on [0, 1]: S(0) = 0, S(1) = 1, derivatives 1..order zero at both ends.

    ``S(s) = s^(n+1) sum_k C(n+k, k) C(2n+1, n-k) (-s)^k``, n = order (degree 2n + 1).
    """
    n = order
    coef = np.zeros(2 * n + 2)
    for k in range(n + 1):
        coef[n + 1 + k] = comb(n + k, k) * comb(2 * n + 1, n - k) * (-1) ** k
    return Polynomial(coef)


def _steps(t: np.ndarray, rho: int, initial: float, steps) -> np.ndarray:
    out = np.zeros((t.size, rho + 1))
    out[:, 0] = initial
    poly = smoothstep(rho)
    derivs = [poly.deriv(n) for n in range(rho + 1)]
    for st in steps:
        s = np.clip((t - st.t_start) / st.duration, 0.0, 1.0)
        inside = (t > st.t_start) & (t < st.t_start + st.duration)
        out[:, 0] += st.height * derivs[0](s)
        for n in range(1, rho + 1):
            out[:, n] += np.where(inside, st.height * derivs[n](s) / st.duration**n, 0.0)
    return out


def make_reference(config: ReferenceConfig):
    """Validate ``config`` and return ``reference(t, rho) -> (len(t), rho + 1)`` array."""
    kind = config.kind
    if kind == "sine":
        comps = [SineComponent(config.amplitude, config.frequency, config.phase)]
    elif kind == "multisine":
        comps = list(config.components)
        if not comps:
            raise ValueError("reference.components must list at least one sine for multisine")
    elif kind == "steps":
        for i, st in enumerate(config.steps):
            if not st.duration > 0:
                raise ValueError(f"reference.steps[{i}].duration must be > 0, got {st.duration}")
    else:
        raise ValueError(f"reference.kind must be one of sine, multisine, steps; got {kind!r}")
    if kind != "steps":
        for i, c in enumerate(comps):
            if not (np.isfinite(c.amplitude) and c.frequency >= 0):
                raise ValueError(
                    f"reference component {i}: amplitude must be finite and frequency >= 0 "
                    f"[Hz], got {c.amplitude}, {c.frequency}"
                )

    def reference(t: np.ndarray, rho: int) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if kind == "steps":
            out = _steps(t, rho, config.initial, config.steps)
        else:
            out = _sines(t, rho, comps)
        out[:, 0] += config.offset
        return out

    return reference
