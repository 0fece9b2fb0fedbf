"""The sampled-data closed loop: measure, control, actuate, advance.

Each control period k (``t_k = k * dt``)::

    y_k = plant.measure()                          # the only thing the controller sees
    u_k = controller.step(t_k, y_k, r_k)           # r_k = [y_d, ..., y_d^(rho)](t_k)
    plant.actuate(u_k, d(t_k)); plant.advance()    # u, d held over the period (ZOH)

The reference and the disturbance depend on time only and are evaluated for the whole
horizon before the loop; the loop writes into preallocated arrays, so its per-step
work is a handful of calls. The truth (``plant.true_state``) is copied to the record
only, on its own explicitly named channel.

The same loop runs compiled (plant, sensor model and controller in one numba function,
:mod:`rhonn_mj.sim.compiled_loop`) when the caller hands ``compiled``, the plant's
compiled surface, and the controller has a compiled step: the same numbers (tested
bit for bit against this loop), about 3x faster. :meth:`Setup.simulate
<rhonn_mj.runners.experiment.Setup.simulate>` does so whenever it can; this Python loop
stays the reference, and runs whatever has no compiled twin (the oracle, a plant whose
methods are patched).

If the controller's state or the control goes non-finite, or the physics goes unstable,
the loop stops, and the :class:`~rhonn_mj.sim.result.Result` holds the rows recorded so far
with ``status = "diverged"``. Any other exception (or Ctrl-C) stops it the same way with
``status = "error"`` (``"interrupted"``) and the exception in ``Result.error``, for the
caller to write what was recorded and re-raise.
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Mapping

import numpy as np

from rhonn_mj.files import raise_if_terminated
from rhonn_mj.sim.compiled_loop import GROUP, has_kernel, judge, run_compiled
from rhonn_mj.sim.protocols import Controller
from rhonn_mj.sim.result import Result

__all__ = ["simulate"]


def simulate(
    plant,
    controller: Controller,
    *,
    reference: np.ndarray,
    disturbance: np.ndarray,
    truth: bool = True,
    hook: Callable[[int], None] | None = None,
    hook_every: int = 100,
    out: Mapping[str, np.ndarray] | None = None,
    divergence_bound: float = np.inf,
    compiled=None,
) -> Result:
    """Run the closed loop for ``len(reference)`` control steps.

    Parameters
    ----------
    plant : a :class:`rhonn_mj.plant.mujoco_plant.MujocoPlant` (or anything with its control
        surface)
    controller : a :class:`~rhonn_mj.sim.protocols.Controller` (one row: ``nsim = 1``)
    reference : (N, rho + 1) reference and its derivatives at ``t_k = k * dt``
    disturbance : (N,) disturbance torque at ``t_k``
    truth : also evaluate the plant's true f and g along the trajectory (after the loop;
        not for a run that was stopped or failed, whose record is written without them)
    hook : called as ``hook(stop)`` after every ``hook_every`` control steps and once at
        the end, with ``stop`` the number of rows recorded so far; the recording (scene
        capture, live streaming) hangs here, reading the arrays it handed in as ``out``.
    out : arrays to fill instead of allocating new ones (e.g. in shared memory for a
        recorder process): ``y`` (N,), ``x_true`` (N, rho), ``outputs``
        (N, len(controller.signals)).
    divergence_bound : a run whose true tracking error ``|y_d - x1|`` exceeds this is
        ``diverged`` at the first such step (its rows are all kept).
    compiled : the plant's compiled surface, a one-row
        :class:`~rhonn_mj.plant.batch_plant.BatchPlant` of ``plant``: the loop runs
        compiled if it has one (``compiled.compiled``) and the controller gives
        ``kernel_args()``; None (or either missing): this Python loop.

    Returns
    -------
    Result with N rows, or fewer if the run diverged.
    """
    n, width = reference.shape
    rho = width - 1
    dt = plant.control_period
    times = np.arange(n) * dt
    out = out or {}
    y = out.get("y", np.empty(n))
    x_true = out.get("x_true", np.empty((n, rho)))
    parts = out.get("outputs", np.empty((n, len(controller.signals))))
    status, diverged_at, error = "ok", None, None

    if hook is not None and hook_every < 1:
        raise ValueError(f"hook_every must be >= 1, got {hook_every}")
    next_hook = hook_every if hook is not None else n + 1

    fast = compiled is not None and bool(compiled.compiled) and has_kernel(controller)
    measure, actuate, advance = plant.measure, plant.actuate, plant.advance
    true_state, step = plant.true_state, controller.step
    outputs = controller.outputs
    k = 0
    done = [0]
    if fast:  # prepared (and compiled) before the clock starts
        stop, code = np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64)
        runner = compiled.runner(
            controller,
            reference=reference,
            disturbance=disturbance,
            y=y[None],
            x_true=x_true[None],
            parts=parts[None],
            stop=stop,
            code=code,
            group=GROUP,
        )
    wall = _time.perf_counter()
    try:
        raise_if_terminated()  # a SIGTERM dropped while the loop was prepared
        if fast:
            run_compiled(
                runner,
                steps=n,
                code=code,
                hook=hook,
                hook_every=hook_every,
                progress=lambda steps: done.__setitem__(0, steps),
            )
            k = int(stop[0])
            if code[0]:  # the controller went non-finite or the physics unstable
                status, diverged_at = "diverged", float(times[k - 1])
        else:
            for k in range(n):
                yk = measure()
                y[k] = yk
                true_state(x_true[k])
                u = step(times[k], yk, reference[k])
                parts[k] = outputs[0]
                actuate(u[0], disturbance[k])
                advance()
                if k + 1 == next_hook:
                    hook(k + 1)
                    next_hook += hook_every
            k = n
    except FloatingPointError:
        parts[k] = outputs[0]
        status, diverged_at = "diverged", float(times[k])
        k += 1
    except BaseException as exc:  # keep the rows recorded so far; the caller re-raises
        status = "interrupted" if isinstance(exc, KeyboardInterrupt) else "error"
        error = exc
        if fast:  # the stretches done (a stretch runs whole or not at all)
            k = done[0]
    wall = _time.perf_counter() - wall
    if hook is not None:
        hook(k)

    status, diverged_at, k = judge(
        status,
        diverged_at,
        k,
        y=y,
        x_true=x_true,
        reference=reference,
        times=times,
        divergence_bound=divergence_bound,
        u=parts[:, 0],
    )

    if out:  # the caller keeps its arrays (shared memory may go away): copy the record
        y, x_true, parts = (np.array(a[:k]) for a in (y, x_true, parts))
    x_true, parts = x_true[:k], parts[:k]
    f_true = g_true = np.full(k, np.nan)
    # The true f, g take two forward passes of MuJoCo per row (17 s for 10^6 rows): a
    # run that was stopped (Ctrl-C, SIGTERM: a scheduler's grace period is ~10 s) or
    # failed is written without them (NaN), so its record reaches the disk in time.
    if truth and error is None:
        try:
            f_true, g_true = plant.true_dynamics(x_true)
        except KeyboardInterrupt as exc:  # Ctrl-C / SIGTERM after the loop: keep the run
            if error is None:
                status, error = "interrupted", exc
    return Result(
        time=times[:k],
        y=y[:k],
        reference=reference[:k],
        x_true=x_true,
        disturbance=disturbance[:k],
        f_true=f_true,
        g_true=g_true,
        signals=tuple(controller.signals),
        outputs=parts,
        controller=getattr(controller, "kind", type(controller).__name__),
        status=status,
        diverged_at=diverged_at,
        loop_wall_s=wall,
        error=error,
        loop="compiled" if fast else "python",
        unit=getattr(plant, "unit", ""),
    )
