"""What a real sensor does to the output: delay, Gaussian noise, quantization.

MuJoCo's sensor ``noise`` attribute is metadata only (the simulator adds none), so the
suite corrupts the clean reading itself::

    y_k = Q( r_{k - n} + w_k ),   w_k ~ N(0, noise_std^2) (seeded),
    Q(v) = quantization * round(v / quantization)   (encoder resolution; 0 = none)

with ``r`` the clean reading and ``n = delay / control_period`` control periods of
transport delay. The delay is either the suite's own ring buffer (``delay_mode:
suite``) or MuJoCo's native sensor delay (``delay_mode: mujoco``), which the plant
sets on the sensor through ``MjSpec`` (then ``n = 0`` here).

Plain numpy; the plant owns one :class:`SensorModel` and calls it once per control step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["SensorConfig", "SensorModel"]

_NOISE_BLOCK = 4096


@dataclass
class SensorConfig:
    """Sensor corruption: ``noise_std`` and ``quantization`` in the output's unit, ``delay`` [s]."""

    name: str = "ideal"
    noise_std: float = 0.0
    quantization: float = 0.0
    delay: float = 0.0
    delay_mode: str = "suite"


class SensorModel:
    """Applies :class:`SensorConfig` to a stream of clean readings, one per control step.

    Parameters
    ----------
    config : SensorConfig
    control_period : [s]; a suite delay must be a whole number of control periods.
    seed : seeds the noise (its own stream of the run's seed, independent of the
        disturbance's turbulence); the same seed gives the same noise sequence.
    """

    def __init__(self, config: SensorConfig, *, control_period: float, seed: int = 0) -> None:
        for name in ("noise_std", "quantization", "delay"):
            value = getattr(config, name)
            if not (np.isfinite(value) and value >= 0):
                raise ValueError(f"sensor.{name} must be a finite number >= 0, got {value!r}")
        if config.delay_mode not in ("suite", "mujoco"):
            raise ValueError(
                f"sensor.delay_mode must be 'suite' or 'mujoco', got {config.delay_mode!r}"
            )
        n = config.delay / control_period
        if config.delay_mode == "suite" and abs(n - round(n)) > 1e-9 * max(1.0, n):
            raise ValueError(
                f"sensor.delay ({config.delay} s) must be a whole number of control periods "
                f"({control_period} s) with delay_mode=suite"
            )
        self.config = config
        self.delay_steps = int(round(n)) if config.delay_mode == "suite" else 0
        self._seed = seed
        self.reset()

    @property
    def is_ideal(self) -> bool:
        c = self.config
        return c.noise_std == 0 and c.quantization == 0 and self.delay_steps == 0

    def reset(self) -> None:
        self._rng = np.random.default_rng([self._seed, 1])  # stream 1 of the seed: sensor noise
        self._noise = np.zeros(0)
        self._k = 0
        self._buffer = np.zeros(self.delay_steps + 1)

    def __call__(self, clean: float) -> float:
        """The sensed value for this control step, given the clean reading."""
        c = self.config
        if self.delay_steps:
            buf = self._buffer
            if self._k == 0:
                buf[:] = clean  # before any history, the sensor shows the first reading
            buf[self._k % buf.size] = clean
            value = buf[(self._k + 1) % buf.size]  # the reading of step k - delay_steps
        else:
            value = clean
        if c.noise_std > 0:
            i = self._k % _NOISE_BLOCK
            if i == 0:
                self._noise = self._rng.standard_normal(_NOISE_BLOCK) * c.noise_std
            value += self._noise[i]
        if c.quantization > 0:
            value = c.quantization * round(value / c.quantization)
        self._k += 1
        return value
