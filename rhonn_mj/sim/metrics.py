"""Scalar metrics of a run, as written to ``metrics.json``.

Errors are measured over ``t >= t_start`` (after the first transient) so that the
numbers describe steady tracking; control effort and activity fractions over the
whole run. Wall-clock times are reported but are the only non-deterministic entries.
"""

from __future__ import annotations

import math

import numpy as np

from rhonn_mj.sim.result import Result

__all__ = ["compute_metrics", "format_summary"]


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else math.nan


def _max_abs(x: np.ndarray) -> float:
    return float(np.max(np.abs(x))) if x.size else math.nan


def compute_metrics(result: Result, *, t_start: float, sim_time_s: float) -> dict:
    """Metrics of ``result``; errors over ``t >= t_start``, the control over the whole run.

    Keys: ``controller`` (kind), ``status``, ``diverged_at``, ``rms_tracking_error``,
    ``max_tracking_error`` [rad or the output's unit], ``rms_observer_error`` (one per
    normal-form state; null where the controller has no estimate of it), ``max_abs_u``,
    ``rms_u``, ``u_total_variation_per_s`` (``sum |u_k+1 - u_k|`` per simulated
    second: how much the control moves, chattering included), one activity fraction per
    signal that names a ``metric`` (``saturation_fraction`` for every controller,
    ``supervisor_active_fraction`` for the RHONN's indicator), ``control_steps``,
    ``sim_time_s``, ``loop_wall_s``, ``loop_s_per_step``, and ``loop`` (``compiled`` or
    ``python``: the loop that ran) when the result says.
    """
    late = result.time >= t_start
    e = result.tracking_error[late]
    obs = result.observer_error[late]
    steps = int(result.time.size)
    u = result.u
    metrics = {
        "controller": result.controller,
        "status": result.status,
        "diverged_at": result.diverged_at,
        "error": None if result.error is None else repr(result.error),
        "t_start": float(t_start),
        "rms_tracking_error": _rms(e),
        "max_tracking_error": _max_abs(e),
        "rms_observer_error": [_rms(obs[:, j]) for j in range(obs.shape[1])],
        "max_abs_u": _max_abs(u),
        "rms_u": _rms(u),
        "u_total_variation_per_s": float(np.sum(np.abs(np.diff(u))) / sim_time_s)
        if steps > 1 and sim_time_s > 0
        else math.nan,
    }
    for signal in result.signals:
        if signal.metric:
            metrics[signal.metric] = float(np.mean(result[signal.name] > 0)) if steps else math.nan
    metrics.update(
        control_steps=steps,
        sim_time_s=float(sim_time_s),
        loop_wall_s=float(result.loop_wall_s),
        loop_s_per_step=float(result.loop_wall_s / steps) if steps else math.nan,
    )
    if result.loop:
        metrics["loop"] = result.loop
    return metrics


def _g(value) -> str:
    return (
        "n/a"
        if value is None or (isinstance(value, float) and math.isnan(value))
        else f"{value:.4g}"
    )


def format_summary(metrics: dict) -> str:
    """A short fixed-width table of the headline metrics."""
    obs = ", ".join(_g(v) for v in metrics["rms_observer_error"])
    status = metrics["status"]
    if metrics["diverged_at"] is not None:
        status += f" at t={metrics['diverged_at']:.3f} s"
    rows = [
        ("controller", metrics["controller"]),
        ("status", status),
        (f"rms tracking error (t>={metrics['t_start']:g} s)", _g(metrics["rms_tracking_error"])),
        ("max tracking error", _g(metrics["max_tracking_error"])),
        ("rms observer error per state", f"[{obs}]"),
        ("max |u|, rms u", f"{_g(metrics['max_abs_u'])}, {_g(metrics['rms_u'])}"),
        ("total variation of u per s", _g(metrics["u_total_variation_per_s"])),
    ]
    rows += [
        (key.replace("_", " "), f"{metrics[key]:.3f}")
        for key in metrics
        if key.endswith("_fraction")
    ]
    rows += [
        ("control steps", f"{metrics['control_steps']}"),
        (
            "loop wall time",
            f"{metrics['loop_wall_s']:.3f} s ({metrics['loop_s_per_step'] * 1e6:.2f} us/step)",
        ),
    ]
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"  {k:<{width}}  {v}" for k, v in rows)
