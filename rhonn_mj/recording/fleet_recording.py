"""A Rerun recording of a fleet: the spread of the tracking error, and the worst plants.

:func:`record_fleet` writes one ``.rrd`` file (atomically, as the single run's
recording) on the ``sim_time`` timeline::

    /fleet/error_band        |y_d - x1| over the plants still running at each step:
                             [p50, p90, p99, max]
    /fleet/worst/error       y_d - x1 of the worst plants [#index, ...]
    /fleet/worst/output      x1 of the worst plants [#index, ...] and y_d
    /run/summary             the fleet's summary (JSON), static

The time series are decimated to at most ``max_points`` samples (every k-th step), so
a long fleet stays a small file. Plain functions over the fleet's arrays (those of
``fleet.npz``); nothing here knows a plant or a controller.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from rerun.chunk import RrdReader

from rhonn_mj.files import temporary_name

__all__ = ["record_fleet", "error_bands"]

TIMELINE = "sim_time"
BANDS = ("p50", "p90", "p99", "max")


def error_bands(error: np.ndarray, stop: np.ndarray) -> np.ndarray:
    """(N, 4) p50, p90, p99 and max of ``|error|`` (nsim, N) over the plants that still
    run at each step (step ``k`` of plant ``i`` counts if ``k < stop[i]``); NaN where none
    does."""
    nsim, n = error.shape
    steps = np.arange(n)
    out = np.full((n, len(BANDS)), np.nan)
    for lo in range(0, n, 4096):  # in slices of the horizon: bounded temporaries
        hi = min(n, lo + 4096)
        e = np.abs(error[:, lo:hi]).astype(float)
        e[steps[None, lo:hi] >= stop[:, None]] = np.nan
        live = ~np.all(np.isnan(e), axis=0)
        if live.any():
            q = np.nanpercentile(e[:, live], [50, 90, 99], axis=0).T
            out[lo:hi][live, :3] = q
            out[lo:hi][live, 3] = np.nanmax(e[:, live], axis=0)
    return out


def record_fleet(
    path: str | Path,
    *,
    time: np.ndarray,
    reference: np.ndarray,
    x1: np.ndarray,
    stop: np.ndarray,
    index: np.ndarray,
    worst: list[int],
    summary: dict | None = None,
    name: str = "fleet",
    max_points: int = 5000,
) -> Path:
    """Write the fleet's recording to ``path`` (module docstring) and return it.

    ``time`` (N,), ``reference`` (N, rho + 1), ``x1`` (nsim, N) the true outputs,
    ``stop`` (nsim,) the steps each plant recorded, ``index`` (nsim,) the plants'
    indices in the fleet, ``worst`` the indices of the plants to show one by one.
    """
    path = Path(path)
    n = time.size
    every = max(1, int(np.ceil(n / max_points)))
    keep = np.arange(0, n, every)
    error = reference[None, :, 0] - x1
    bands = error_bands(error, stop)[keep]
    rows = [int(np.flatnonzero(index == w)[0]) for w in worst if np.any(index == w)]
    labels = [f"#{int(index[r])}" for r in rows]

    blueprint = rrb.Blueprint(
        rrb.Vertical(
            rrb.TimeSeriesView(origin="/fleet/error_band", name="|y_d - x1| over the fleet"),
            rrb.TimeSeriesView(origin="/fleet/worst/error", name="y_d - x1, worst plants"),
            rrb.TimeSeriesView(origin="/fleet/worst/output", name="x1, worst plants, and y_d"),
        ),
        collapse_panels=True,
    )
    stream = rr.RecordingStream("rhonn_mj", recording_id=None)
    partial = temporary_name(path)
    stream.save(partial, default_blueprint=blueprint)
    try:
        stream.send_recording_name(name)
        t = time[keep]

        def send(entity: str, values: np.ndarray, names: list[str]) -> None:
            width = values.shape[1]
            stream.log(entity, rr.SeriesLines(names=names), static=True)
            stream.send_columns(
                entity,
                indexes=[rr.TimeColumn(TIMELINE, duration=t)],
                columns=rr.Scalars.columns(
                    scalars=np.ascontiguousarray(values).reshape(-1)
                ).partition([width] * len(t)),
            )

        send("/fleet/error_band", bands, list(BANDS))
        if rows:
            worst_error = np.stack([_cut(error[r], stop[r]) for r in rows], axis=1)[keep]
            worst_x1 = np.stack([_cut(x1[r], stop[r]) for r in rows], axis=1)[keep]
            send("/fleet/worst/error", worst_error, labels)
            send(
                "/fleet/worst/output",
                np.column_stack([worst_x1, reference[keep, 0]]),
                [*labels, "y_d"],
            )
        if summary is not None:
            text = json.dumps(summary, indent=2, default=str)
            stream.log(
                "/run/summary", rr.TextDocument(text, media_type=rr.MediaType.TEXT), static=True
            )
        stream.disconnect()
        for _ in RrdReader(partial).stream():  # written whole (a full disk shows here)
            pass
        partial.replace(path)
    except BaseException:
        stream.disconnect()
        partial.unlink(missing_ok=True)
        raise
    return path


def _cut(values: np.ndarray, stop: int) -> np.ndarray:
    """``values`` with the steps after ``stop`` (a diverged plant) as NaN."""
    out = np.array(values, dtype=float)
    out[int(stop) :] = np.nan
    return out
