"""Disturbance torques d(t), applied by the plant on the controlled joint.

The paper does not say where d(t) enters; here it is an input-matched torque on the
actuated joint (``qfrc_applied`` in MuJoCo), so on the arm it adds ``d / M = 2 d`` to the
angular acceleration, the same path as the control torque (a stated choice,
docs/paper_notes.md#where-the-disturbance-enters).

A disturbance depends on time only (and the seed), so it is evaluated on the whole time
grid before the loop starts: ``disturbance(t) -> (len(t),)``. Every kind adds the
constant ``offset`` (on the helicopter rig: the main-rotor reaction torque).

- ``none``: only ``offset``.
- ``sine``: ``amplitude sin(2 pi frequency t + phase)`` from ``t_start`` on.
- ``step``: ``amplitude`` from ``t_start`` on.
- ``gust``: discrete "1 - cosine" gusts, the standard shape of MIL-F-8785C,
  ``amplitude / 2 (1 - cos(2 pi (t - t_i) / gust_duration))`` for each gust start
  ``t_i = t_start + i gust_period``, plus seeded turbulence: white noise of standard
  deviation ``turbulence_std`` through a first-order filter of time constant
  ``turbulence_tau`` (stationary standard deviation ``turbulence_std``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DisturbanceConfig", "make_disturbance"]


@dataclass
class DisturbanceConfig:
    """Settings of d(t) [N m]; ``kind`` is none, sine, step or gust; frequency in Hz."""

    kind: str = "none"
    amplitude: float = 0.0
    frequency: float = 10.0 / (2.0 * np.pi)
    phase: float = 0.0
    offset: float = 0.0
    t_start: float = 0.0
    gust_duration: float = 1.0
    gust_period: float = 5.0
    turbulence_std: float = 0.0
    turbulence_tau: float = 0.5


KINDS = ("none", "sine", "step", "gust")


def _turbulence(t: np.ndarray, std: float, tau: float, seed: int) -> np.ndarray:
    """First-order (Gauss-Markov) filtered noise with stationary std ``std``.

    ``x[k] = a x[k-1] + sqrt(1 - a^2) std w[k]``, ``a = exp(-dt / tau)``, from a stationary
    ``x[-1] ~ N(0, std^2)``. Its first n values do not depend on ``len(t)``.
    """
    if std == 0 or t.size < 2:
        return np.zeros_like(t)
    dt = float(t[1] - t[0])
    a = np.exp(-dt / tau)
    # The stationary start x0 has a stream of its own (4) and w has stream 2 (the sensor
    # has 1, the fleet 3), so neither depends on how many values the other draws: a run
    # of any length sees the same turbulence over its first steps.
    x0 = np.random.default_rng([seed, 4]).standard_normal() * std
    w = np.random.default_rng([seed, 2]).standard_normal(t.size) * std * np.sqrt(1 - a * a)
    import scipy.signal  # here: importing it costs about a second, most runs need none

    out, _ = scipy.signal.lfilter([1.0], [1.0, -a], w, zi=[a * x0])
    return out


def make_disturbance(config: DisturbanceConfig, *, seed: int = 0):
    """Validate ``config`` and return ``disturbance(t) -> (len(t),)`` torque array."""
    kind = config.kind
    if kind not in KINDS:
        raise ValueError(f"disturbance.kind must be one of {', '.join(KINDS)}; got {kind!r}")
    for name in ("amplitude", "frequency", "phase", "offset", "t_start", "turbulence_std"):
        if not np.isfinite(getattr(config, name)):
            raise ValueError(f"disturbance.{name} must be finite, got {getattr(config, name)}")
    for name in ("frequency", "turbulence_std"):
        if getattr(config, name) < 0:
            raise ValueError(f"disturbance.{name} must be >= 0, got {getattr(config, name)}")
    for name in ("gust_duration", "gust_period", "turbulence_tau"):
        if not getattr(config, name) > 0:
            raise ValueError(f"disturbance.{name} must be > 0 [s], got {getattr(config, name)}")
    if kind == "gust" and config.gust_duration > config.gust_period:
        raise ValueError(
            f"disturbance.gust_duration ({config.gust_duration} s) must not exceed "
            f"disturbance.gust_period ({config.gust_period} s)"
        )

    def disturbance(t: np.ndarray) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        on = t >= config.t_start
        if kind == "none":
            d = np.zeros_like(t)
        elif kind == "sine":
            w = 2.0 * np.pi * config.frequency
            d = np.where(on, config.amplitude * np.sin(w * t + config.phase), 0.0)
        elif kind == "step":
            d = np.where(on, config.amplitude, 0.0)
        else:
            since = np.mod(t - config.t_start, config.gust_period)
            inside = on & (since < config.gust_duration)
            shape = 0.5 * (1.0 - np.cos(2.0 * np.pi * since / config.gust_duration))
            d = np.where(inside, config.amplitude * shape, 0.0)
            d = d + _turbulence(t, config.turbulence_std, config.turbulence_tau, seed)
        return d + config.offset

    return disturbance
