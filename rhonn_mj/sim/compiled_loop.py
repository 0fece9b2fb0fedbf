"""The closed loop compiled, for one plant or many: the driver around the plant's own loop.

The reference loop is :func:`rhonn_mj.sim.loop.simulate`, in Python, one plant. Its
compiled twin runs the same steps in numba, plant and controller together: the plant side
gives ``runner(controller, ...)(k0, k1)`` (a :class:`~rhonn_mj.plant.batch_plant.BatchPlant`,
whose rows may be one plant or a fleet) and the controller its compiled step
(``controller.kernel_args()``, :meth:`rhonn_mj.control.base.ControllerBase.kernel_args`).
This module, plain numpy (the compiled loop itself lives with the plant, which calls
MuJoCo), drives it:

- :func:`run_compiled` runs the horizon in stretches: between two calls of the
  recording hook (``hook_every`` steps, so the scene capture sees the same states as in
  the Python loop), at most ``chunk`` steps per call (so Ctrl-C and a progress bar are
  served), stopping when every row has stopped;
- :func:`judge` is the verdict after the loop that ``simulate`` gives a run (non-finite
  output, the divergence bound), shared by both loops;
- :func:`simulate_batch` runs ``nsim`` plants with one controller of ``nsim`` rows,
  compiled when it can (each row on its own, rows spread over threads), else the same
  loop in Python in lockstep, and returns a :class:`BatchRun`, each row of which is the
  :class:`~rhonn_mj.sim.result.Result` that :func:`~rhonn_mj.sim.loop.simulate` gives for
  that plant alone (tested equal).

A row stops where its single run would: at the step where its controller went non-finite
or MuJoCo found its physics unstable (that step kept, ``status = "diverged"``); the
other rows run on.
"""

from __future__ import annotations

import sys
import time as _time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from rhonn_mj.files import raise_if_terminated
from rhonn_mj.sim.protocols import Signal, kernel_of
from rhonn_mj.sim.result import Result

__all__ = ["has_kernel", "note_python_loop", "run_compiled", "judge", "simulate_batch", "BatchRun"]

#: The longest stretch of steps run by one compiled call (a few ms of a single plant).
CHUNK = 4096
#: Rows a compiled call steps in lockstep (one controller call for them all: the
#: controller's per-call cost is shared; measured on the rig, 16 rows cost 1.1x the
#: bare physics where one by one cost 1.3x).
GROUP = 16


def _touched(shape) -> np.ndarray:
    """Zeros of ``shape`` with every page written (mapped) already."""
    a = np.empty(shape)
    a.fill(0.0)
    return a


def has_kernel(controller) -> bool:
    """True if ``controller`` gives a compiled step: a
    :class:`~rhonn_mj.sim.protocols.CompiledController` whose ``kernel_args()`` is not None."""
    return kernel_of(controller) is not None


#: The kinds already said to run on the Python loop (:func:`note_python_loop`).
_NOTED: set[str] = set()


def note_python_loop(controller, *, file=None) -> bool:
    """Say once per process and kind, on stderr, that ``controller`` has no compiled step
    and runs on the Python reference loop; True if it said so now."""
    kind = str(getattr(controller, "kind", type(controller).__name__))
    if kind in _NOTED:
        return False
    _NOTED.add(kind)
    print(
        f"note: controller {kind!r} has no compiled step (kernel_args()): it runs on the "
        "Python reference loop (the same numbers, slower)",
        file=sys.stderr if file is None else file,
        flush=True,
    )
    return True


def run_compiled(
    run: Callable[[int, int], None],
    *,
    steps: int,
    code: np.ndarray,
    hook: Callable[[int], None] | None = None,
    hook_every: int = 0,
    progress: Callable[[int], None] | None = None,
    chunk: int = CHUNK,
) -> int:
    """Run ``steps`` control steps of a prepared compiled loop, in stretches.

    ``run`` is the plant's ``runner(controller, ...)`` for the run's arrays (it writes
    the record and ``stop``, ``code``); ``code`` (nsim,), the rows' stop codes it sets
    (0 while a row runs): the loop ends when every row has stopped. ``hook(k)`` is
    called after step ``k`` for every multiple ``k`` of ``hook_every`` reached while a
    row still runs, as the Python loop calls it; ``progress(k)`` after every stretch of
    at most ``chunk`` steps. Returns the steps done (the last stretch's end).
    """
    n = steps
    k = 0
    while k < n and np.any(code == 0):
        raise_if_terminated()
        k1 = min(n, k + chunk)
        if hook is not None:
            k1 = min(k1, (k // hook_every + 1) * hook_every)
        run(k, k1)
        k = k1
        if progress is not None:
            progress(k)
        if hook is not None and k % hook_every == 0 and np.any(code == 0):
            hook(k)
    return k


def judge(status, diverged_at, k, *, y, x_true, reference, times, divergence_bound, u=None):
    """The loop's verdict on a run of ``k`` recorded rows: ``(status, diverged_at, k)``.

    An "ok" run whose sensed output or whose control ``u`` (the applied control, column 0
    of the outputs) went non-finite is diverged at its first such step (the rows after it
    dropped): a controller that returns NaN without raising (a plug-in's) is caught here,
    though MuJoCo, zeroing a bad control, keeps the plant finite. One whose true tracking
    error exceeds ``divergence_bound`` is diverged at the first such step (every row kept).
    """
    for values in (y, u):
        if status == "ok" and values is not None and not np.all(np.isfinite(values[:k])):
            bad = int(np.argmax(~np.isfinite(values[:k])))
            status, diverged_at, k = "diverged", float(times[bad]), bad + 1
    if status == "ok" and k:
        over = np.abs(reference[:k, 0] - x_true[:k, 0]) > divergence_bound
        if over.any():
            status, diverged_at = "diverged", float(times[int(np.argmax(over))])
    return status, diverged_at, k


@dataclass
class BatchRun:
    """The record of ``nsim`` closed-loop runs of one horizon (arrays with a row axis).

    ``y`` (nsim, N), ``x_true`` (nsim, N, rho), ``outputs`` (nsim, N, C): the first C
    of the controller's ``signals`` (kept in ``signals``); row ``i`` holds ``stop[i]``
    recorded steps (the rest is undefined), ``status[i]`` is "ok" or "diverged",
    ``diverged_at[i]`` NaN or the time it diverged; ``compiled`` says which loop ran;
    ``unit`` is the output's (the plants'). A loop stopped by Ctrl-C or SIGTERM keeps
    its record: the rows still running then hold the steps done, status
    ``"interrupted"``, and ``error`` is the interrupt (the caller re-raises it).
    """

    time: np.ndarray
    reference: np.ndarray
    disturbance: np.ndarray
    y: np.ndarray
    x_true: np.ndarray
    outputs: np.ndarray
    signals: tuple[Signal, ...]
    controller: str
    stop: np.ndarray
    status: np.ndarray
    diverged_at: np.ndarray
    loop_wall_s: float
    compiled: bool
    unit: str = ""
    error: BaseException | None = None  # Ctrl-C, SIGTERM: the rows still running say so

    @property
    def nsim(self) -> int:
        return int(self.stop.size)

    def result(self, i: int) -> Result:
        """Row ``i`` as the :class:`Result` of a single run (views; no truth f, g)."""
        k = int(self.stop[i])
        nan = np.full(k, np.nan)
        return Result(
            time=self.time[:k],
            y=self.y[i, :k],
            reference=self.reference[:k],
            x_true=self.x_true[i, :k],
            disturbance=self.disturbance[:k],
            f_true=nan,
            g_true=nan,
            signals=self.signals,
            outputs=self.outputs[i, :k],
            controller=self.controller,
            status=str(self.status[i]),
            diverged_at=None if np.isnan(self.diverged_at[i]) else float(self.diverged_at[i]),
            loop_wall_s=self.loop_wall_s / self.nsim,
            loop="compiled" if self.compiled else "python",
            unit=self.unit,
        )


def simulate_batch(
    plant,
    controller,
    *,
    reference: np.ndarray,
    disturbance: np.ndarray,
    divergence_bound: float = np.inf,
    columns: int | None = None,
    progress: Callable[[int], None] | None = None,
    parallel: bool = True,
    compiled: bool | None = None,
    chunk: int = CHUNK,
    group: int = GROUP,
) -> BatchRun:
    """Run ``plant.nsim`` closed loops over ``len(reference)`` steps; reset both first.

    Parameters
    ----------
    plant : a :class:`~rhonn_mj.plant.batch_plant.BatchPlant` (or anything with its surface)
    controller : one controller with ``nsim = plant.nsim`` rows
    reference, disturbance : (N, rho + 1) and (N,), the same for every row
    divergence_bound : as :func:`~rhonn_mj.sim.loop.simulate`, per row
    columns : keep the first ``columns`` of the controller's outputs (default all; a
        fleet keeps u and the saturation flag)
    progress : called with the number of steps done, now and then
    parallel : spread the rows over numba's threads (compiled loop)
    compiled : None: the compiled loop if the plant and the controller have one, else
        the Python loop; True: require it; False: the Python loop
    chunk : the most steps of one compiled call (``progress`` is called between them)
    group : rows stepped in lockstep by one compiled call (the numbers do not depend on it)
    """
    nsim = plant.nsim
    if controller.nsim != nsim:
        raise ValueError(f"the controller drives {controller.nsim} simulations, not {nsim}")
    n, width = reference.shape
    rho = width - 1
    signals = tuple(controller.signals)[: columns or None]
    ncol = len(signals)
    times = np.arange(n) * plant.control_period
    available = bool(getattr(plant, "compiled", False)) and has_kernel(controller)
    if compiled and not available:
        raise ValueError(
            f"no compiled loop for controller {getattr(controller, 'kind', controller)!r} "
            "on this plant (the controller needs kernel_args(), the plant MujocoPlant's own "
            "surface)"
        )
    use = available if compiled is None else bool(compiled)
    if compiled is None and bool(getattr(plant, "compiled", False)) and not use:
        note_python_loop(controller)
    controller.reset()
    plant.reset()
    # The record, its pages touched now: a fleet's record is large (1024 rigs over 2 s:
    # 100 MB), and the first write to each page of a fresh allocation costs a page fault,
    # measured at 4-8 % of the fleet's loop; that is the allocation's cost, not the loop's.
    y = _touched((nsim, n))
    x_true = _touched((nsim, n, rho))
    parts = _touched((nsim, n, ncol))
    stop = np.zeros(nsim, dtype=np.int64)
    code = np.zeros(nsim, dtype=np.int64)
    if use:  # prepared (and compiled) before the clock starts, as a single run's
        run = plant.runner(
            controller,
            reference=reference,
            disturbance=disturbance,
            y=y,
            x_true=x_true,
            parts=parts,
            stop=stop,
            code=code,
            parallel=parallel,
            group=group,
        )
    wall = _time.perf_counter()
    error = None
    try:
        if use:
            run_compiled(run, steps=n, code=code, progress=progress, chunk=chunk)
        else:
            _lockstep(
                plant,
                controller,
                reference,
                disturbance,
                times,
                y,
                x_true,
                parts,
                stop,
                code,
                progress,
            )
    except KeyboardInterrupt as exc:  # keep the steps done; the caller re-raises
        error = exc
    wall = _time.perf_counter() - wall
    status = np.where(code == 0, "ok", "diverged").astype(object)
    if error is not None:
        status[code == 0] = "interrupted"
    diverged_at = np.full(nsim, np.nan)
    for i in np.flatnonzero(code != 0):
        diverged_at[i] = times[stop[i] - 1]
    for i in range(nsim):
        s, at, k = judge(
            str(status[i]),
            None if np.isnan(diverged_at[i]) else diverged_at[i],
            int(stop[i]),
            y=y[i],
            x_true=x_true[i],
            reference=reference,
            times=times,
            divergence_bound=divergence_bound,
            u=parts[i, :, 0],
        )
        status[i], diverged_at[i], stop[i] = s, np.nan if at is None else at, k
    return BatchRun(
        time=times,
        reference=reference,
        disturbance=disturbance,
        y=y,
        x_true=x_true,
        outputs=parts,
        signals=signals,
        controller=getattr(controller, "kind", type(controller).__name__),
        stop=stop,
        status=status.astype(str),
        diverged_at=diverged_at,
        loop_wall_s=wall,
        compiled=use,
        unit=getattr(plant.plants[0], "unit", "") if getattr(plant, "plants", None) else "",
        error=error,
    )


def _lockstep(
    plant, controller, reference, disturbance, times, y, x_true, parts, stop, code, progress
):
    """The Python loop of :func:`simulate_batch`: every row in lockstep, one controller
    step for all rows per control period (for controllers without a compiled step).

    A row whose outputs go non-finite (or, if the controller cannot say which, every
    live row) stops when the controller raises; a row MuJoCo finds unstable when the
    plant marks it.
    """
    n = reference.shape[0]
    ncol = parts.shape[2]
    alive = np.ones(plant.nsim, dtype=bool)
    outputs = controller.outputs
    done = 0  # the steps every running row has finished (kept when interrupted)
    try:
        for k in range(n):
            yk = plant.measure()
            y[:, k] = yk
            plant.true_state(x_true[:, k])
            try:
                controller.step(times[k], yk, reference[k])
                bad = np.zeros(plant.nsim, dtype=bool)
            except FloatingPointError:
                bad = ~np.all(np.isfinite(outputs), axis=1) & alive
                if not bad.any():
                    bad = alive.copy()
            parts[:, k] = outputs[:, :ncol]
            bad &= alive
            stop[bad], code[bad] = k + 1, 1
            alive &= ~bad
            plant.actuate(np.where(alive, outputs[:, 0], 0.0), disturbance[k])
            plant.advance(rows=alive)
            unstable = plant.unstable & alive
            stop[unstable], code[unstable] = k + 1, 2
            alive &= ~unstable
            done = k + 1
            if progress is not None and ((k + 1) % CHUNK == 0 or k + 1 == n):
                progress(k + 1)
            if not alive.any():
                break
    except KeyboardInterrupt:
        stop[alive & (code == 0)] = done
        raise
    stop[alive] = n
