"""Scalar metrics of a run, as written to ``metrics.json``.

Errors are measured over ``t >= t_start`` (after the first transient) so that the
numbers describe steady tracking; control effort and activity fractions over the
whole run. Wall-clock times are reported but are the only non-deterministic entries.
Errors are in the output's unit (``unit``: rad for a hinge, m for a slide), the control
in the actuator's own (``ctrl``, as MuJoCo takes it).

The verdict ``tracking`` says whether a run that ended ``ok`` tracked at all: it is
``poor`` if its RMS tracking error is at least ``poor_error_fraction`` times the RMS
deviation of the reference from its own mean over the same window (an error of the
order of what is to be tracked: holding still scores an RMS error of about one such
deviation), or if the input was saturated more than ``poor_saturation`` of the run;
else ``good``. ``status`` keeps saying how the run ended (ok, diverged, error,
interrupted); ``tracking`` is null for a run that did not end ok. A reference that is
constant over the window has no deviation to compare with, and only the saturation
counts.
"""

from __future__ import annotations

import math

import numpy as np

from rhonn_mj.sim.result import Result
from rhonn_mj.sim.units import derivative_units

__all__ = [
    "POOR_ERROR_FRACTION",
    "POOR_SATURATION",
    "compute_metrics",
    "format_summary",
    "tracking_verdict",
]

#: Defaults of ``metrics.poor_error_fraction`` and ``metrics.poor_saturation``.
POOR_ERROR_FRACTION = 0.5
POOR_SATURATION = 0.5


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else math.nan


def _max_abs(x: np.ndarray) -> float:
    return float(np.max(np.abs(x))) if x.size else math.nan


def tracking_verdict(
    status: str,
    rms: float,
    spread: float,
    saturated: float,
    unit: str = "",
    *,
    poor_error_fraction: float = POOR_ERROR_FRACTION,
    poor_saturation: float = POOR_SATURATION,
) -> tuple[str | None, str | None]:
    """``(tracking, reason)`` (module docstring): ``("poor", why)``, ``("good", None)``,
    or ``(None, None)`` for a run that did not end ok.

    ``rms`` the RMS tracking error and ``spread`` the reference's RMS deviation over the
    scored window, ``saturated`` the fraction of the run's steps with the input
    saturated, ``unit`` the output's (for the reason's text).
    """
    if status != "ok" or not math.isfinite(rms):
        return None, None
    reasons = []
    if spread > 0 and rms >= poor_error_fraction * spread:
        reasons.append(
            f"RMS error {rms:.3g} {unit} >= {poor_error_fraction:g} x the reference's RMS "
            f"deviation {spread:.3g} {unit}"
        )
    if saturated > poor_saturation:
        reasons.append(f"input saturated {saturated:.0%} of the run (> {poor_saturation:.0%})")
    return ("poor", "; ".join(reasons)) if reasons else ("good", None)


def compute_metrics(
    result: Result,
    *,
    t_start: float,
    sim_time_s: float,
    poor_error_fraction: float = POOR_ERROR_FRACTION,
    poor_saturation: float = POOR_SATURATION,
) -> dict:
    """Metrics of ``result``; errors over ``t >= t_start``, the control over the whole run.

    Keys: ``controller`` (kind), ``status``, ``tracking`` (``good``, ``poor`` or null,
    the module docstring's verdict) and ``tracking_reason`` (why poor, else null),
    ``diverged_at``, ``unit`` (the output's: rad, m) and ``units`` (of each metric that
    has one), ``rms_tracking_error``, ``max_tracking_error``, ``reference_rms_deviation``
    (of y_d from its mean over the window), ``rms_observer_error`` (one per normal-form
    state, in unit, unit/s, ...; null where the controller has no estimate of it),
    ``max_abs_u``, ``rms_u``, ``u_total_variation_per_s`` (``sum |u_k+1 - u_k|`` per
    simulated second: how much the control moves, chattering included), one activity
    fraction per signal that names a ``metric`` (``saturation_fraction`` for every
    controller, ``supervisor_active_fraction`` for the RHONN's indicator),
    ``control_steps``, ``sim_time_s``, ``loop_wall_s``, ``loop_s_per_step``, and ``loop``
    (``compiled`` or ``python``: the loop that ran) when the result says.
    """
    late = result.time >= t_start
    e = result.tracking_error[late]
    obs = result.observer_error[late]
    yd = result.reference[late, 0]
    steps = int(result.time.size)
    u = result.u
    unit = result.unit
    metrics = {
        "controller": result.controller,
        "status": result.status,
        "tracking": None,
        "tracking_reason": None,
        "diverged_at": result.diverged_at,
        "error": None if result.error is None else repr(result.error),
        "unit": unit,
        "units": {
            "rms_tracking_error": unit,
            "max_tracking_error": unit,
            "reference_rms_deviation": unit,
            "rms_observer_error": derivative_units(unit, obs.shape[1]),
            "max_abs_u": "ctrl",
            "rms_u": "ctrl",
            "u_total_variation_per_s": "ctrl/s",
        },
        "t_start": float(t_start),
        "rms_tracking_error": _rms(e),
        "max_tracking_error": _max_abs(e),
        "reference_rms_deviation": _rms(yd - np.mean(yd)) if yd.size else math.nan,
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
    metrics["tracking"], metrics["tracking_reason"] = tracking_verdict(
        result.status,
        metrics["rms_tracking_error"],
        metrics["reference_rms_deviation"],
        float(np.mean(result.saturated)) if steps else math.nan,
        unit,
        poor_error_fraction=poor_error_fraction,
        poor_saturation=poor_saturation,
    )
    return metrics


def _g(value) -> str:
    return (
        "n/a"
        if value is None or (isinstance(value, float) and math.isnan(value))
        else f"{value:.4g}"
    )


def format_summary(metrics: dict) -> str:
    """A short fixed-width table of the headline metrics, errors with their unit; a run
    that tracked poorly says so on the line below its status."""
    unit = metrics.get("unit") or ""
    units = derivative_units(unit, len(metrics["rms_observer_error"])) if unit else None
    obs = ", ".join(
        _g(v) + (f" {units[j]}" if units and _g(v) != "n/a" else "")
        for j, v in enumerate(metrics["rms_observer_error"])
    )
    status = metrics["status"]
    if metrics["diverged_at"] is not None:
        status += f" at t={metrics['diverged_at']:.3f} s"

    def err(value) -> str:
        text = _g(value)
        return f"{text} {unit}" if unit and text != "n/a" else text

    rows = [("controller", metrics["controller"]), ("status", status)]
    if metrics.get("tracking") == "poor":
        rows.append(("tracking", f"POOR: {metrics['tracking_reason']}"))
    elif metrics.get("tracking") == "good":
        rows.append(("tracking", "good"))
    rows += [
        (f"rms tracking error (t>={metrics['t_start']:g} s)", err(metrics["rms_tracking_error"])),
        ("max tracking error", err(metrics["max_tracking_error"])),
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
