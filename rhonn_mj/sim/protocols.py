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

The contract of a controller class, the built-in ones and plug-ins from outside the
package alike (:mod:`rhonn_mj.control.registry`, ``docs/own_controller.md``):

- required: :class:`ControllerClass` (``kind``, ``Config``, ``nominal_gain``, the
  constructor ``(config, *, relative_degree, dt, u_limits, nsim)``) building a
  :class:`Controller` (``reset``, ``step``, ``signals``, ``outputs``, ``nsim``,
  ``u_limits``);
- optional: ``kernel_args()`` (:class:`CompiledController`: a compiled step, for the
  compiled loop; without it the Python reference loop runs) and ``needs_truth``
  (:class:`TruthController`: the oracle's truth channel, handed as ``truth=``).

:func:`contract_problems` and :func:`instance_problems` check a class and a built
controller against it, for the registry to refuse a plug-in in one line.

This module is plain Python: no mujoco, no rerun, no hydra.
"""

from __future__ import annotations

import inspect
from dataclasses import asdict, dataclass, fields, is_dataclass
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np

__all__ = [
    "Signal",
    "Controller",
    "CompiledController",
    "HasKernel",
    "TruthController",
    "ControllerClass",
    "TruthChannel",
    "contract_problems",
    "instance_problems",
    "kernel_of",
    "needs_truth",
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


@runtime_checkable
class Controller(Protocol):
    """What the loop needs of a controller (a built one; its class: :class:`ControllerClass`).

    Implementations hold their state as arrays with ``nsim`` rows and write one row of
    :attr:`outputs` per simulation at every step; ``outputs[:, 0]`` is the applied
    control ``u`` and ``outputs[:, 1]`` the saturation flag (:data:`U`,
    :data:`SATURATED`). ``step`` raises ``FloatingPointError`` when its state or the
    control goes non-finite (``outputs`` then holds the offending row).

    Attributes
    ----------
    kind : the name it is registered under (``controller.kind``)
    nominal_gain : the field of its ``Config`` holding its prior of the input gain g
        (eq. 6), or None (``compare``'s poor-prior case sets it)
    signals : the columns of ``outputs``, ``signals[:2] == (U, SATURATED)``
    outputs : (nsim, len(signals)) float array, rewritten at every step
    nsim : the rows (simulations) it drives in lockstep
    u_limits : (u_min, u_max) it saturates to
    """

    kind: ClassVar[str]
    nominal_gain: ClassVar[str | None]
    signals: tuple[Signal, ...]
    outputs: np.ndarray  # (nsim, len(signals))
    nsim: int
    u_limits: tuple[float, float]

    def reset(self) -> None:
        """Back to the initial state (every row); the loop calls it before a run."""
        ...

    def step(self, t: float, y, reference: np.ndarray) -> np.ndarray:
        """One control period: ``y`` (nsim,) sensed output at ``t``, ``reference`` (rho + 1,)
        ``[y_d, y_d', ..., y_d^(rho)]``; returns ``outputs[:, 0]``, the control to hold."""
        ...


@runtime_checkable
class HasKernel(Protocol):
    """The optional part of :class:`CompiledController` alone (what the loop checks)."""

    def kernel_args(self) -> tuple[Any, tuple[np.ndarray, ...]] | None:
        """``(kernel, args)``, or None for no compiled step (:class:`CompiledController`)."""
        ...


@runtime_checkable
class CompiledController(Controller, HasKernel, Protocol):
    """Optional: a controller with a compiled step, for the compiled loop.

    ``kernel_args()`` returns ``(kernel, args)``, or None for no compiled step (the
    Python reference loop then runs it). ``kernel`` is a numba-compiled function at
    module scope, ``kernel(y, ref, args, lo, hi) -> bool``, doing what :meth:`step` does
    for rows ``lo:hi`` only (reading ``y[lo:hi]`` and ``ref`` (1, rho + 1), writing rows
    ``lo:hi`` of ``outputs``; False if anything went non-finite); ``args`` a tuple of the
    controller's live arrays it works on (state, parameters, ``outputs``): a loop calling
    it leaves the controller as :meth:`step` would. Per-row arrays have ``nsim`` rows.
    """


@runtime_checkable
class TruthController(Controller, Protocol):
    """Optional: ``needs_truth = True`` makes a controller an oracle: the registry hands
    it the plant's :class:`TruthChannel` as the constructor's ``truth=`` (absent or
    False: model-free, sees ``(t, y, reference)`` only)."""

    needs_truth: ClassVar[bool]


class ControllerClass(Protocol):
    """A controller class, as the registry takes it (built-in or plug-in).

    ``Config`` is its settings' schema: a dataclass with a ``kind`` field defaulting to
    ``kind`` (best derived from :class:`rhonn_mj.control.base.ControllerConfig`, which
    adds ``u_min``/``u_max``), stored in Hydra's ConfigStore as
    ``controller/<kind>_schema``; the constructor raises ``ValueError`` naming the
    setting (``controller.<field>``) for a bad value, before the first step.
    """

    kind: ClassVar[str]
    Config: ClassVar[type]
    nominal_gain: ClassVar[str | None]

    def __call__(
        self,
        config: Any,
        *,
        relative_degree: int,
        dt: float,
        u_limits: tuple[float, float],
        nsim: int,
    ) -> Controller: ...


#: The methods and class attributes :func:`contract_problems` requires of a class, and
#: the attributes :func:`instance_problems` requires of a built controller.
REQUIRED_METHODS = ("reset", "step")
REQUIRED_CLASS_ATTRIBUTES = ("kind", "Config", "nominal_gain")
REQUIRED_INSTANCE_ATTRIBUTES = ("signals", "outputs", "nsim", "u_limits")


def needs_truth(cls) -> bool:
    """The optional ``needs_truth`` of a controller class or object (False if absent)."""
    return bool(getattr(cls, "needs_truth", False))


def kernel_of(controller) -> tuple[Any, tuple] | None:
    """The compiled step ``(kernel, args)`` of ``controller``, or None if it has none
    (no ``kernel_args``, or it returns None): :class:`CompiledController`."""
    if not isinstance(controller, HasKernel):
        return None
    return controller.kernel_args()


def _takes(func, *args, **kwargs) -> bool:
    try:
        inspect.signature(func).bind(*args, **kwargs)
    except TypeError:
        return False
    except ValueError:  # no signature (a builtin): do not guess
        return True
    return True


def contract_problems(cls) -> list[str]:
    """What ``cls`` lacks of :class:`ControllerClass` (empty if nothing): short phrases,
    e.g. ``["step()", "Config"]``, or ``["a class (it is a function)"]``."""
    if not inspect.isclass(cls):
        return [f"a class (it is {_kind_of(cls)})"]
    problems = [f"{name}()" for name in REQUIRED_METHODS if not callable(getattr(cls, name, None))]
    problems += [name for name in REQUIRED_CLASS_ATTRIBUTES if not hasattr(cls, name)]
    if problems:
        return problems
    kind, config, gain = cls.kind, cls.Config, cls.nominal_gain
    if not (isinstance(kind, str) and kind.isidentifier()):
        problems.append(f"kind as an identifier string (got {kind!r})")
    if not (inspect.isclass(config) and is_dataclass(config)):
        problems.append(f"Config as a dataclass (got {_kind_of(config)})")
    else:
        names = {f.name: f for f in fields(config)}
        if "kind" not in names:
            problems.append("a kind field in Config")
        elif names["kind"].default != kind:
            problems.append(
                f"Config.kind defaulting to {kind!r} (it defaults to {names['kind'].default!r})"
            )
        if gain is not None and gain not in names:
            problems.append(f"nominal_gain naming a field of Config (got {gain!r})")
    if gain is not None and not isinstance(gain, str):
        problems.append(f"nominal_gain as a str or None (got {gain!r})")
    if hasattr(cls, "needs_truth") and not isinstance(cls.needs_truth, bool):
        problems.append(f"needs_truth as a bool (got {cls.needs_truth!r})")
    if hasattr(cls, "kernel_args") and not callable(cls.kernel_args):
        problems.append("kernel_args() as a method")
    if not _takes(cls.step, None, 0.0, 0.0, None):
        problems.append("step(t, y, reference)")
    ctor = dict(relative_degree=1, dt=1.0, u_limits=(-1.0, 1.0), nsim=1)
    if needs_truth(cls):
        ctor["truth"] = None
    if not _takes(cls, None, **ctor):
        signature = ", ".join(f"{k}" for k in ctor)
        problems.append(f"a constructor (config, *, {signature})")
    return problems


def instance_problems(controller, nsim: int) -> list[str]:
    """What a built ``controller`` (of ``nsim`` rows) lacks of :class:`Controller`."""
    problems = [n for n in REQUIRED_INSTANCE_ATTRIBUTES if not hasattr(controller, n)]
    if problems:
        return problems
    signals = controller.signals
    if not (isinstance(signals, tuple | list) and all(isinstance(s, Signal) for s in signals)):
        return ["signals as a tuple of Signal"]
    if [s.name for s in signals[:2]] != [U.name, SATURATED.name]:
        problems.append("signals starting with U and SATURATED (rhonn_mj.sim.protocols)")
    outputs = controller.outputs
    shape = (nsim, len(signals))
    if not (isinstance(outputs, np.ndarray) and outputs.shape == shape):
        got = getattr(outputs, "shape", type(outputs).__name__)
        problems.append(f"outputs of shape (nsim, len(signals)) = {shape} (got {got})")
    elif outputs.dtype != np.float64:
        problems.append(f"outputs of dtype float64 (got {outputs.dtype})")
    if controller.nsim != nsim:
        problems.append(f"nsim = {nsim} (got {controller.nsim!r})")
    limits = controller.u_limits
    if not (isinstance(limits, tuple | list) and len(limits) == 2):
        problems.append(f"u_limits as (u_min, u_max) (got {limits!r})")
    return problems


def _kind_of(obj) -> str:
    if inspect.ismodule(obj):
        return "a module"
    if inspect.isroutine(obj):
        return "a function"
    return f"a {type(obj).__name__}" if not inspect.isclass(obj) else f"the class {obj.__name__}"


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
