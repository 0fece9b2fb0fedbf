"""The record of one closed-loop run: plain numpy arrays, one row per control step.

`Result` is what the sampled-data loop returns and what metrics, the trajectory file,
the Rerun recorder and the figures read. Everything here is data; nothing imports
a simulator.

Array shapes use ``N`` for the number of recorded control steps (the run may have
stopped early, see ``status``) and ``rho`` for the relative degree.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

__all__ = ["Result", "CONTROL_OUTPUTS"]

#: The parts of one control step a controller reports, in the column order of its
#: ``outputs`` array (one row per simulation).
CONTROL_OUTPUTS = (
    "u",
    "u_main",
    "u_supervisor",
    "indicator",
    "saturated",
    "f_hat",
    "g_hat",
    "w1_norm",
    "w2_norm",
)


@dataclass
class Result:
    """Trajectory of one run, sampled at the control period.

    Attributes
    ----------
    time : (N,) simulated time of each control step [s]
    y : (N,) sensed output the controller received
    reference : (N, rho + 1) y_d and its derivatives up to order rho
    x_hat : (N, rho) observer state (eq. 15)
    x_true : (N, rho) true normal-form state from the simulator (truth channel; the
        controller never sees it)
    u : (N,) applied control, after saturation
    u_main : (N,) main (certainty-equivalence) control u_mn (eq. 25/29)
    u_supervisor : (N,) supervisory term I* u_s (eq. 30, 37)
    indicator : (N,) smooth indicator I* in [0, 1] (eq. 38)
    saturated : (N,) True where the commanded control hit the input limits
    f_hat, g_hat : (N,) RHONN estimates W1^T z and W2^T z (eq. 15)
    f_true, g_true : (N,) the plant's true f and g at the same state (truth channel)
    w1_norm, w2_norm : (N,) Euclidean norms of the weight vectors
    disturbance : (N,) disturbance torque d(t) applied to the plant
    status : "ok", "diverged", "error" or "interrupted"
    diverged_at : simulated time of the first non-finite value, or None
    loop_wall_s : wall-clock seconds spent in the control loop
    error : the exception that stopped the loop (status "error" or "interrupted"), not saved
    """

    time: np.ndarray
    y: np.ndarray
    reference: np.ndarray
    x_hat: np.ndarray
    x_true: np.ndarray
    u: np.ndarray
    u_main: np.ndarray
    u_supervisor: np.ndarray
    indicator: np.ndarray
    saturated: np.ndarray
    f_hat: np.ndarray
    g_hat: np.ndarray
    f_true: np.ndarray
    g_true: np.ndarray
    w1_norm: np.ndarray
    w2_norm: np.ndarray
    disturbance: np.ndarray
    status: str = "ok"
    diverged_at: float | None = None
    loop_wall_s: float = 0.0
    error: BaseException | None = None

    @property
    def relative_degree(self) -> int:
        return int(self.x_hat.shape[1])

    @property
    def tracking_error(self) -> np.ndarray:
        """(N,) y_d - x_1, the tracking error of the true output (truth channel).

        The metrics use this one: the sensed y carries the sensor's noise, quantization
        and delay, which are not tracking errors of the plant.
        """
        return self.reference[:, 0] - self.x_true[:, 0]

    @property
    def measured_tracking_error(self) -> np.ndarray:
        """(N,) y_d - y, the tracking error as the controller sees it."""
        return self.reference[:, 0] - self.y

    @property
    def observer_error(self) -> np.ndarray:
        """(N, rho) x - x_hat, the observation error of every normal-form state."""
        return self.x_true - self.x_hat

    def array_fields(self) -> dict[str, np.ndarray]:
        return {
            f.name: getattr(self, f.name)
            for f in fields(self)
            if isinstance(getattr(self, f.name), np.ndarray)
        }

    def save_npz(self, path: str | Path) -> None:
        """Write every array plus ``status`` and ``diverged_at`` to an ``.npz`` file."""
        np.savez(
            path,
            **self.array_fields(),
            status=np.array(self.status),
            diverged_at=np.array(np.nan if self.diverged_at is None else self.diverged_at),
        )

    @classmethod
    def load_npz(cls, path: str | Path) -> Result:
        with np.load(path) as data:
            arrays = {
                f.name: data[f.name]
                for f in fields(cls)
                if f.name in data.files and f.name not in ("status", "diverged_at", "loop_wall_s")
            }
            diverged_at = float(data["diverged_at"])
            return cls(
                **arrays,
                status=str(data["status"]),
                diverged_at=None if np.isnan(diverged_at) else diverged_at,
            )
