"""The surfaces the loop joins: a controller, a plant, and the plant's truth channel.

Every controller, the paper's RHONN controller and each baseline alike, implements
:class:`Controller`: ``reset()``, ``step(t, y, reference)`` on the sensed output only,
state with a leading simulation axis (``nsim`` rows), and :attr:`Controller.signals`,
the names of the columns it writes into :attr:`Controller.outputs` at every step (like
python-control's output labels). The result, the metrics, the Rerun entity tree and
blueprint and the figures are built from these names and from the :class:`Signal`
descriptions alone; nothing outside a controller's own module knows its internals.

The truth (the simulator's state, the plant's true f and g) goes to the record through
the plant's truth channel (:class:`TruthChannel`); of the controllers only an oracle
that declares ``needs_truth = True`` is handed it (:mod:`rhonn_mj.control.registry`).

This module is plain Python: no mujoco, no rerun, no hydra.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import ClassVar, Protocol

import numpy as np

__all__ = [
    "Signal",
    "Controller",
    "TruthChannel",
    "U",
    "SATURATED",
    "state_estimates",
    "signals_from_dicts",
]

#: Truth quantities a signal can estimate: the normal-form states and f, g (eq. 6).
TRUTH_QUANTITIES = ("x1", "x2", "x3", "f", "g")


@dataclass(frozen=True)
class Signal:
    """One column of a controller's ``outputs``: what it is and how to show it.

    Attributes
    ----------
    name : column name, unique within the controller (``u``, ``u_main``, ``x1_hat``, ...)
    group : the plot (Rerun entity ``/controller/<group>``) it is drawn in, with the other
        signals of the same group as named series
    label : the series name shown in plots (defaults to ``name``)
    estimates : the truth quantity this signal estimates (``x1`` .. ``x3``, ``f``, ``g``),
        or empty: estimates are plotted against the truth and their errors measured
    step : draw as a step function (flags, indicators)
    metric : if set, ``metrics.json`` reports ``metric`` = the fraction of steps where the
        signal is > 0 (e.g. ``supervisor_active_fraction``)
    on, off : if set, text events logged when the signal becomes > 0 and returns to 0
    """

    name: str
    group: str
    label: str = ""
    estimates: str = ""
    step: bool = False
    metric: str = ""
    on: str = ""
    off: str = ""

    def __post_init__(self) -> None:
        if self.estimates and self.estimates not in TRUTH_QUANTITIES:
            raise ValueError(
                f"Signal {self.name!r}: estimates must be one of {TRUTH_QUANTITIES}, "
                f"got {self.estimates!r}"
            )

    @property
    def series(self) -> str:
        return self.label or self.name

    def as_dict(self) -> dict:
        return asdict(self)


#: Column 0 of every controller's outputs: the applied control, after saturation.
U = Signal("u", "control")
#: Column 1 of every controller's outputs: 1 where the commanded control hit a limit.
SATURATED = Signal(
    "saturated",
    "saturation",
    step=True,
    metric="saturation_fraction",
    on="saturation start",
    off="saturation end",
)


def state_estimates(rho: int, *, group: str = "observer") -> tuple[Signal, ...]:
    """Signals ``x1_hat .. x{rho}_hat``: an observer's estimate of the normal-form state."""
    return tuple(Signal(f"x{i}_hat", group, estimates=f"x{i}") for i in range(1, rho + 1))


def signals_from_dicts(items) -> tuple[Signal, ...]:
    """Signals back from their :meth:`Signal.as_dict` form (files, worker pipes)."""
    return tuple(Signal(**dict(item)) for item in items)


class Controller(Protocol):
    """What the loop needs of a controller.

    Implementations hold their state as arrays with ``nsim`` rows and write one row of
    :attr:`outputs` per simulation at every step; ``outputs[:, 0]`` is the applied
    control ``u`` and ``outputs[:, 1]`` the saturation flag (:data:`U`,
    :data:`SATURATED`). ``step`` raises ``FloatingPointError`` when its state or the
    control goes non-finite (``outputs`` then holds the offending row).
    """

    kind: ClassVar[str]
    #: The setting holding the controller's prior of the input gain g (eq. 6), or None.
    nominal_gain: ClassVar[str | None]
    signals: tuple[Signal, ...]
    outputs: np.ndarray  # (nsim, len(signals))
    nsim: int
    u_limits: tuple[float, float]

    def reset(self) -> None: ...

    def step(self, t: float, y, reference: np.ndarray) -> np.ndarray: ...


class TruthChannel(Protocol):
    """The plant's truth, for the record and the oracle only (never a model-free controller).

    ``state(out)`` writes the true normal-form state ``[x1 .. x_rho]`` at the current
    time; ``normal_form(t)`` returns ``(x, f, g)``: the true state at the current instant
    and the true f, g of ``x_rho' = f + g u`` there (the disturbance at ``t`` included).
    A channel that cannot give them raises ``ValueError`` (naming the reason) when it is
    made.
    """

    def state(self, out: np.ndarray) -> np.ndarray: ...

    def normal_form(self, t: float) -> tuple[np.ndarray, float, float]: ...
