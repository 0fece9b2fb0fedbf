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
    """Metrics of ``result``; errors over ``t >= t_start``.

    Keys: ``status``, ``diverged_at``, ``rms_tracking_error``, ``max_tracking_error``
    [rad or the output's unit], ``rms_observer_error`` (one per normal-form state),
    ``max_abs_u``, ``saturation_fraction``, ``supervisor_active_fraction`` (I* > 0),
    ``control_steps``, ``sim_time_s``, ``loop_wall_s``, ``loop_s_per_step``.
    """
    late = result.time >= t_start
    e = result.tracking_error[late]
    obs = result.observer_error[late]
    steps = int(result.time.size)
    return {
        "status": result.status,
        "diverged_at": result.diverged_at,
        "error": None if result.error is None else repr(result.error),
        "t_start": float(t_start),
        "rms_tracking_error": _rms(e),
        "max_tracking_error": _max_abs(e),
        "rms_observer_error": [_rms(obs[:, j]) for j in range(obs.shape[1])],
        "max_abs_u": _max_abs(result.u),
        "saturation_fraction": float(np.mean(result.saturated)) if steps else math.nan,
        "supervisor_active_fraction": float(np.mean(result.indicator > 0)) if steps else math.nan,
        "control_steps": steps,
        "sim_time_s": float(sim_time_s),
        "loop_wall_s": float(result.loop_wall_s),
        "loop_s_per_step": float(result.loop_wall_s / steps) if steps else math.nan,
    }


def format_summary(metrics: dict) -> str:
    """A short fixed-width table of the headline metrics."""
    obs = ", ".join(f"{v:.3g}" for v in metrics["rms_observer_error"])
    rows = [
        (
            "status",
            metrics["status"]
            + (
                f" at t={metrics['diverged_at']:.3f} s"
                if metrics["diverged_at"] is not None
                else ""
            ),
        ),
        (
            f"rms tracking error (t>={metrics['t_start']:g} s)",
            f"{metrics['rms_tracking_error']:.4g}",
        ),
        ("max tracking error", f"{metrics['max_tracking_error']:.4g}"),
        ("rms observer error per state", f"[{obs}]"),
        ("max |u|", f"{metrics['max_abs_u']:.3f}"),
        ("saturation fraction", f"{metrics['saturation_fraction']:.3f}"),
        ("supervisor active fraction", f"{metrics['supervisor_active_fraction']:.3f}"),
        ("control steps", f"{metrics['control_steps']}"),
        (
            "loop wall time",
            f"{metrics['loop_wall_s']:.3f} s ({metrics['loop_s_per_step'] * 1e6:.2f} us/step)",
        ),
    ]
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"  {k:<{width}}  {v}" for k, v in rows)
