"""The record of one closed-loop run: plain numpy arrays, one row per control step.

`Result` is what the sampled-data loop returns and what metrics, the trajectory file,
the Rerun recorder and the figures read. Besides the plant side (time, sensed output,
reference, the truth) it holds the controller's outputs as a table whose columns are
named by the controller's :class:`~rhonn_mj.sim.protocols.Signal` list, so nothing here
knows any one controller. Everything here is data; nothing imports a simulator.

Array shapes use ``N`` for the number of recorded control steps (the run may have
stopped early, see ``status``) and ``rho`` for the relative degree.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rhonn_mj.sim.protocols import Signal, signals_from_dicts

__all__ = ["Result"]

# Arrays of the plant side, saved under these names; signal columns use their own names.
_PLANT_ARRAYS = ("time", "y", "reference", "x_true", "disturbance", "f_true", "g_true")


@dataclass
class Result:
    """Trajectory of one run, sampled at the control period.

    Attributes
    ----------
    time : (N,) simulated time of each control step [s]
    y : (N,) sensed output the controller received
    reference : (N, rho + 1) y_d and its derivatives up to order rho
    x_true : (N, rho) true normal-form state from the simulator (truth channel; the
        controller never sees it, unless it is the oracle)
    disturbance : (N,) disturbance torque d(t) applied to the plant
    f_true, g_true : (N,) the plant's true f and g at the same state (truth channel;
        NaN where the plant cannot give them)
    signals : the controller's signals, the columns of ``outputs``
    outputs : (N, len(signals)) the controller's outputs at every step; column 0 is the
        applied control u, column 1 the saturation flag
    controller : the controller's kind (``rhonn``, ``pid``, ...)
    status : "ok", "diverged", "error" or "interrupted"
    diverged_at : simulated time of the first non-finite value, or None
    loop_wall_s : wall-clock seconds spent in the control loop
    loop : the loop that ran: "compiled" (:mod:`rhonn_mj.sim.compiled_loop`) or "python"
        (the reference loop; a controller without a compiled step); "" if not known
    error : the exception that stopped the loop (status "error" or "interrupted"), not saved
    unit : the unit of the output y (and of the reference and the tracking error), from
        the plant: ``"rad"`` for a hinge, ``"m"`` for a slide; ``""`` if unknown
    """

    time: np.ndarray
    y: np.ndarray
    reference: np.ndarray
    x_true: np.ndarray
    disturbance: np.ndarray
    f_true: np.ndarray
    g_true: np.ndarray
    signals: tuple[Signal, ...]
    outputs: np.ndarray
    controller: str = ""
    status: str = "ok"
    diverged_at: float | None = None
    loop_wall_s: float = 0.0
    error: BaseException | None = None
    loop: str = ""
    unit: str = ""

    def __post_init__(self) -> None:
        names = [s.name for s in self.signals]
        clash = sorted(set(names) & set(_PLANT_ARRAYS)) or sorted(
            {n for n in names if names.count(n) > 1}
        )
        if clash:
            raise ValueError(
                f"controller signal names must be unique and not {_PLANT_ARRAYS}: {clash}"
            )
        self._column = {name: i for i, name in enumerate(names)}

    # -- the controller's signals, by name ------------------------------------------------
    def __getitem__(self, name: str) -> np.ndarray:
        """(N,) the column of signal ``name``; KeyError lists the signals there are."""
        try:
            return self.outputs[:, self._column[name]]
        except KeyError:
            raise KeyError(
                f"no signal {name!r} from controller {self.controller!r}; it has "
                f"{list(self._column)}"
            ) from None

    def __contains__(self, name: str) -> bool:
        return name in self._column

    @property
    def u(self) -> np.ndarray:
        """(N,) applied control, after saturation."""
        return self.outputs[:, 0]

    @property
    def saturated(self) -> np.ndarray:
        """(N,) True where the commanded control hit the input limits."""
        return self.outputs[:, 1] > 0.5

    def estimate(self, quantity: str) -> np.ndarray | None:
        """(N,) the controller's estimate of truth quantity ``quantity`` (x1, f, ...), or None."""
        for s in self.signals:
            if s.estimates == quantity:
                return self[s.name]
        return None

    # -- derived --------------------------------------------------------------------------
    @property
    def relative_degree(self) -> int:
        return int(self.x_true.shape[1])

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
        """(N, rho) x - x_hat of every normal-form state; NaN where the controller has no
        estimate of that state."""
        err = np.full(self.x_true.shape, np.nan)
        for j in range(self.relative_degree):
            est = self.estimate(f"x{j + 1}")
            if est is not None:
                err[:, j] = self.x_true[:, j] - est
        return err

    # -- files ----------------------------------------------------------------------------
    def save_npz(self, path: str | Path) -> None:
        """Write every array, each signal's column under its name, the signal list (JSON),
        the controller kind, ``status``, ``diverged_at`` and ``unit`` to an ``.npz`` file."""
        np.savez(
            path,
            **{name: getattr(self, name) for name in _PLANT_ARRAYS},
            **{s.name: self[s.name] for s in self.signals},
            signals=np.array(json.dumps([s.as_dict() for s in self.signals])),
            controller=np.array(self.controller),
            status=np.array(self.status),
            diverged_at=np.array(np.nan if self.diverged_at is None else self.diverged_at),
            unit=np.array(self.unit),
        )

    @classmethod
    def load_npz(cls, path: str | Path) -> Result:
        with np.load(path) as data:
            signals = signals_from_dicts(json.loads(str(data["signals"])))
            outputs = np.column_stack([data[s.name] for s in signals])
            diverged_at = float(data["diverged_at"])
            return cls(
                **{name: data[name] for name in _PLANT_ARRAYS},
                signals=signals,
                outputs=outputs,
                controller=str(data["controller"]),
                status=str(data["status"]),
                diverged_at=None if np.isnan(diverged_at) else diverged_at,
                unit=str(data["unit"]) if "unit" in data.files else "",
            )
