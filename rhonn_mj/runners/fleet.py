"""Many plants, one controller setting: a fleet, its summary, its shards.

The paper's claim is that one model-free controller serves helicopters of different
types and parameters. A fleet tests it at scale: ``fleet.nsim`` copies of a plant, each
with its own physical parameters (sampled log-uniformly within a factor ``fleet.spread``
of the config's values, :func:`sample_parameters`) and its own sensor-noise seed (the
run's ``seed + i`` for plant ``i``), driven by one controller (any kind but the oracle)
with one row of state per plant. The plants are a
:class:`~rhonn_mj.plant.batch_plant.BatchPlant` and the loop is
:func:`rhonn_mj.sim.compiled_loop.simulate_batch`: compiled, each plant's whole closed
loop on its own (sensor model included), the plants spread over ``fleet.nthread``
threads; in Python in lockstep for a controller without a compiled step. Plant ``i`` of
a fleet is exactly the single run of that plant (tested bit for bit, sensor noise on).
A plant that diverges stops there, as its single run would; the others run on.

:func:`run_fleet` writes, atomically, into the output directory:

- ``fleet.json``: ``summary`` (counts ok / diverged / out of M_e, ``poor``: the ok
  plants whose ``tracking`` is poor (:mod:`rhonn_mj.sim.metrics`), percentiles p50,
  p90, p99 and max of the RMS and max tracking errors after ``metrics.t_start`` over
  the plants that did not diverge, in ``unit`` (the output's: rad, m), the worst plants
  with their parameters) and ``runs`` (each plant's index, seed, parameters, status,
  tracking and metrics, as ``metrics.json`` has them);
- ``fleet.npz``: the plants' ``y``, ``x_true``, ``u`` (plant, step), ``status``,
  ``diverged_at``, the varied parameters, ``time`` and ``reference``;
- ``fleet.png``: the RMS and max errors against each varied parameter;
- ``fleet.rrd`` (``recording.mode=file``, the default; ``off``: none): the Rerun
  recording of the percentile bands of the tracking error over the fleet and of the
  worst plants' traces (:mod:`rhonn_mj.recording.fleet_recording`).

A fleet stopped by Ctrl-C or SIGTERM keeps what it recorded, as a single run does: the
plants still running hold the steps done with status ``interrupted``, ``fleet.json``'s
``status`` (and its summary's) is ``interrupted``, ``fleet.npz`` and ``fleet.png`` are
written (no ``fleet.rrd``: the grace period is short), then the interrupt is re-raised.
``status`` is otherwise ``ok``, or ``diverged`` when every plant diverged. An output
directory that holds any tool's results is refused (``overwrite=true`` replaces a fleet's
or a run's files only).

Sharding: ``fleet.shard`` / ``fleet.num_shards`` run one contiguous slice of the same
sampled fleet as one job; :func:`gather` joins the shards' outputs into the files one
job would have written (the same ``summary`` and ``runs``; the wall times add up).
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
from dataclasses import asdict
from pathlib import Path

import numba
import numpy as np
from omegaconf.errors import OmegaConfBaseException

from rhonn_mj.config import FleetConfig
from rhonn_mj.control.registry import make_controller
from rhonn_mj.files import (
    atomic_write,
    claimed,
    terminate_as_interrupt,
    tool_outputs,
    write_text,
)
from rhonn_mj.plant.batch_plant import BatchPlant
from rhonn_mj.plant.mujoco_plant import PARAMETERS, MujocoPlant
from rhonn_mj.runners.exit_status import SettingError
from rhonn_mj.runners.experiment import _setting_message, build, resolve_model_path
from rhonn_mj.runners.validation import check_memory
from rhonn_mj.sim.compiled_loop import simulate_batch
from rhonn_mj.sim.metrics import compute_metrics
from rhonn_mj.sim.protocols import needs_truth

__all__ = [
    "sample_parameters",
    "shard_rows",
    "fleet_m_e",
    "build_plants",
    "simulate_fleet",
    "run_fleet",
    "summarize",
    "gather",
]

#: Metrics of a run that describe the machine, not the plant: left out of fleet.json runs.
_WALL_KEYS = ("loop_wall_s", "loop_s_per_step", "controller", "error")
#: Summary entries that are wall-clock times (a gathered fleet adds its shards' up).
WALL_SUMMARY_KEYS = ("loop_wall_s", "loop_s_per_sim_step")
#: How many of the worst plants the summary lists.
WORST = 5


def sample_parameters(base: dict[str, float | None], config: FleetConfig) -> list[dict]:
    """Per-simulation parameters: ``base`` with the ``vary`` entries scaled at random.

    All ``config.nsim`` plants are sampled (a shard takes its slice of them), so every
    shard of a fleet sees the same plants. Raises ValueError naming ``fleet.*`` for a bad
    size, spread or parameter name, or a varied parameter that the plant config leaves
    unset (there is no value to scale).
    """
    if config.nsim < 1:
        raise ValueError(f"fleet.nsim must be >= 1, got {config.nsim}")
    if not (np.isfinite(config.spread) and config.spread >= 1.0):
        raise ValueError(f"fleet.spread must be a finite factor >= 1, got {config.spread}")
    unknown = sorted(set(config.vary) - set(PARAMETERS))
    if unknown:
        raise ValueError(f"fleet.vary: unknown parameter(s) {unknown}; known: {sorted(PARAMETERS)}")
    for name in config.vary:
        if base.get(name) is None:
            raise ValueError(
                f"fleet.vary: plant.{name} has no value in this plant config to vary around; "
                f"set plant.{name}"
            )
    rng = np.random.default_rng([config.seed, 3])  # stream 3 of the seed
    log_spread = np.log(config.spread)
    out = []
    for _ in range(config.nsim):
        params = dict(base)
        for name in config.vary:
            params[name] = base[name] * float(np.exp(rng.uniform(-log_spread, log_spread)))
        out.append(params)
    return out


def shard_rows(config: FleetConfig) -> range:
    """The plants (global indices) of shard ``config.shard`` of ``config.num_shards``:
    contiguous slices whose sizes differ by at most one.

    Raises ValueError naming ``fleet.shard`` / ``fleet.num_shards`` when the shard is
    not in ``[0, num_shards)`` or there are more shards than plants.
    """
    nsim, n, i = config.nsim, config.num_shards, config.shard
    if nsim < 1:
        raise ValueError(f"fleet.nsim must be >= 1, got {nsim}")
    if not isinstance(n, int) or not 1 <= n <= nsim:
        raise ValueError(
            f"fleet.num_shards must be an integer in [1, fleet.nsim = {nsim}], got {n!r}"
        )
    if not isinstance(i, int) or not 0 <= i < n:
        raise ValueError(
            f"fleet.shard must be an integer in [0, fleet.num_shards = {n}) (0-based), got {i!r}"
        )
    lo = i * (nsim // n) + min(i, nsim % n)
    return range(lo, lo + nsim // n + (1 if i < nsim % n else 0))


def fleet_m_e(c) -> tuple[float | None, str | None]:
    """``(M_e, the setting it comes from)``: an enabled supervisor's ``m_e``, else
    ``fleet.m_e`` (None: not counted). Setting both is an error naming them."""
    sup = getattr(c.controller, "supervisor", None)
    if sup is not None and getattr(sup, "enabled", False):
        if c.fleet.m_e is not None:
            raise ValueError(
                f"fleet.m_e is set ({c.fleet.m_e}), but the controller's supervisor defines "
                f"M_e (controller.supervisor.m_e = {sup.m_e}); remove fleet.m_e"
            )
        return float(sup.m_e), "controller.supervisor.m_e"
    if c.fleet.m_e is None:
        return None, None
    if not (math.isfinite(c.fleet.m_e) and c.fleet.m_e > 0):
        raise ValueError(f"fleet.m_e must be a finite number > 0 or null, got {c.fleet.m_e}")
    return float(c.fleet.m_e), "fleet.m_e"


def build_plants(c, params: list[dict], rows, *, progress: bool = False) -> list[MujocoPlant]:
    """The plants ``rows`` (global indices) of the fleet, plant ``i`` with ``params[i]``
    and the sensor seed ``c.seed + i``."""
    bar = _bar(len(rows), "building plants", unit="plant") if progress else None
    plants = []
    for i in rows:
        plants.append(
            MujocoPlant(
                resolve_model_path(c.plant.mjcf),
                actuator=c.plant.actuator,
                sensor=c.plant.sensor,
                relative_degree=c.plant.relative_degree,
                control_period=c.sim.control_period,
                parameters=params[i],
                sensor_model=c.sensor,
                **c.plant.options(),
                seed=c.seed + i,
            )
        )
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    return plants


def simulate_fleet(
    plants: list[MujocoPlant],
    controller,
    *,
    reference: np.ndarray,
    disturbance: np.ndarray,
    nthread: int = 0,
    divergence_bound: float = np.inf,
    columns: int | None = 2,
    progress=None,
    compiled: bool | None = None,
    chunk: int = 1000,
):
    """Run ``len(plants)`` closed loops; ``controller`` has ``nsim = len(plants)``.

    The plants must come from the same MJCF (same structure) and may differ in their
    parameters and seeds. Returns the :class:`~rhonn_mj.sim.compiled_loop.BatchRun`
    (row ``i`` is the single run of ``plants[i]``, ``.result(i)``).
    """
    if controller.nsim != len(plants):
        raise ValueError(f"the controller drives {controller.nsim} simulations, not {len(plants)}")
    if nthread < 0:
        raise ValueError(f"fleet.nthread must be >= 0 (0: all CPUs), got {nthread}")
    batch = BatchPlant(plants)
    threads = numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(min(nthread, threads) if nthread else threads)
    try:
        return simulate_batch(
            batch,
            controller,
            reference=reference,
            disturbance=disturbance,
            divergence_bound=divergence_bound,
            columns=columns,
            progress=progress,
            parallel=numba.get_num_threads() > 1,
            compiled=compiled,
            chunk=chunk,
        )
    finally:
        numba.set_num_threads(threads)


def _bar(total: int, desc: str, unit: str):
    """A tqdm progress bar on stderr, quiet when stderr is not a terminal (or without tqdm)."""
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm is a dependency
        return None
    return tqdm(total=total, desc=desc, unit=unit, disable=not sys.stderr.isatty(), leave=False)


def _config_digest(c) -> str:
    """A hash of the resolved config without how the fleet is split and run (shard,
    num_shards, nthread): one job and every shard of the same fleet share it (gather
    checks it)."""
    d = asdict(c)
    split = ("shard", "num_shards", "nthread")
    d["fleet"] = {k: v for k, v in d["fleet"].items() if k not in split}
    return hashlib.sha256(json.dumps(d, sort_keys=True, default=str).encode()).hexdigest()[:16]


def _clean(value):
    """NaN and infinities as null (valid JSON), recursively."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    if isinstance(value, np.generic):
        return _clean(value.item())
    return value


def _percentiles(values: list[float]) -> dict | None:
    if not values:
        return None
    v = np.asarray(values, dtype=float)
    return {
        "p50": float(np.percentile(v, 50)),
        "p90": float(np.percentile(v, 90)),
        "p99": float(np.percentile(v, 99)),
        "max": float(np.max(v)),
    }


def summarize(runs: list[dict], meta: dict) -> dict:
    """The fleet's summary from its ``runs`` (fleet.json's) and ``meta`` (the fleet's
    settings and wall times): the same for one job and for its gathered shards."""
    ok = [r for r in runs if r["status"] == "ok"]
    poor = [r for r in ok if r.get("tracking") == "poor"]
    rms = [r["rms_tracking_error"] for r in ok if r["rms_tracking_error"] is not None]
    peak = [r["max_tracking_error"] for r in ok if r["max_tracking_error"] is not None]
    m_e = meta.get("m_e")
    out_of = (
        None
        if m_e is None
        else sum(
            1 for r in ok if r["max_tracking_error"] is not None and r["max_tracking_error"] > m_e
        )
    )

    def badness(r):  # diverged first (earliest first), then poor, then the largest max error
        if r["status"] == "diverged":
            return (0, r["diverged_at"] if r["diverged_at"] is not None else 0.0)
        if r["status"] != "ok":  # interrupted: not measured
            return (3, 0.0)
        return (1 if r.get("tracking") == "poor" else 2, -(r["max_tracking_error"] or 0.0))

    worst = sorted(runs, key=badness)[:WORST]
    summary = {
        key: meta[key]
        for key in (
            "experiment",
            "plant",
            "controller",
            "sensor",
            "vary",
            "spread",
            "fleet_seed",
            "t_start",
            "unit",
            "m_e",
            "m_e_setting",
            "compiled",
            "config_digest",
        )
    }
    diverged = sum(r["status"] == "diverged" for r in runs)
    interrupted = sum(r["status"] == "interrupted" for r in runs)
    summary.update(
        status=fleet_status(runs),
        nsim=len(runs),
        ok=len(ok),
        poor=len(poor),
        diverged=diverged,
        interrupted=interrupted,
        out_of_m_e=out_of,
        within_m_e=None if out_of is None else len(ok) - out_of,
        rms_tracking_error=_percentiles(rms),
        max_tracking_error=_percentiles(peak),
        median_rms_tracking_error=float(np.median(rms)) if rms else None,
        worst_rms_tracking_error=float(np.max(rms)) if rms else None,
        worst_max_tracking_error=float(np.max(peak)) if peak else None,
        worst=[
            {
                "index": r["index"],
                "status": r["status"],
                "tracking": r.get("tracking"),
                "diverged_at": r["diverged_at"],
                "rms_tracking_error": r["rms_tracking_error"],
                "max_tracking_error": r["max_tracking_error"],
                "parameters": r["parameters"],
            }
            for r in worst
        ],
        loop_wall_s=meta["loop_wall_s"],
        loop_s_per_sim_step=meta["loop_wall_s"] / max(1, meta["sim_steps"]),
    )
    return _clean(summary)


def fleet_status(runs: list[dict]) -> str:
    """``interrupted`` if any plant was stopped, ``diverged`` if every plant diverged,
    else ``ok`` (a fleet is run to find the plants that diverge)."""
    if any(r["status"] == "interrupted" for r in runs):
        return "interrupted"
    if runs and all(r["status"] == "diverged" for r in runs):
        return "diverged"
    return "ok"


def _refuse_occupied(out_dir: Path, overwrite: bool) -> None:
    """Refuse an ``out_dir`` holding any tool's results; ``overwrite`` removes a fleet's
    or a run's files (the others are still refused)."""
    found = tool_outputs(out_dir)
    mine = set(tool_outputs(out_dir, ["fleet", "run"]))
    if overwrite and found and set(found) <= mine:
        for name in found:
            (out_dir / name).unlink(missing_ok=True)
        return
    if found:
        raise SettingError(
            f"the output directory {str(out_dir)!r} already holds results ({', '.join(found)}); "
            "choose another hydra.run.dir"
            + (", or pass overwrite=true to replace it" if set(found) <= mine else "")
        )


def _runs(out, rows, params, c, vary) -> list[dict]:
    """fleet.json's ``runs``: each plant's index, seed, parameters, status and metrics."""
    runs = []
    dt = c.sim.control_period
    for j, i in enumerate(rows):
        result = out.result(j)
        m = compute_metrics(
            result,
            t_start=c.metrics.t_start,
            sim_time_s=result.time.size * dt,
            **c.metrics.verdict(),
        )
        for key in _WALL_KEYS:
            m.pop(key, None)
        m.pop("rms_observer_error", None)  # a fleet keeps u and the saturation flag only
        ok = m["status"] == "ok"
        runs.append(
            _clean(
                {
                    "index": int(i),
                    "seed": int(c.seed + i),
                    "parameters": {k: params[i][k] for k in vary},
                    "status": m["status"],
                    "tracking": m["tracking"],
                    "diverged_at": m["diverged_at"],
                    "rms_tracking_error": m["rms_tracking_error"] if ok else None,
                    "max_tracking_error": m["max_tracking_error"] if ok else None,
                    "metrics": m,
                }
            )
        )
    return runs


def run_fleet(cfg, *, out_dir=".", quiet: bool = False) -> dict:
    """Build the experiment of ``cfg`` for its fleet (or the shard of it), run it, and
    write ``fleet.json``, ``fleet.npz`` and ``fleet.png`` (module docstring); return the
    summary.

    Raises :class:`~rhonn_mj.runners.exit_status.SettingError` (a ValueError) naming the
    setting for a bad one, before any plant is built and any simulation step. Ctrl-C and
    SIGTERM: what was recorded is written (status ``interrupted``), then re-raised.
    """
    with terminate_as_interrupt():
        return _run_fleet(cfg, out_dir=out_dir, quiet=quiet)


def _run_fleet(cfg, *, out_dir=".", quiet: bool = False) -> dict:
    try:
        setup = build(cfg)  # validates every setting on one plant first
        c = setup.config
        rows = shard_rows(c.fleet)
        m_e, m_e_setting = fleet_m_e(c)
        params = sample_parameters(c.plant.parameters(), c.fleet)
        n = setup.reference.shape[0]
        check_memory(n * len(rows), c.plant.relative_degree + 4, setting="fleet.nsim")
        if c.recording.mode not in ("file", "off"):
            raise ValueError(
                f"recording.mode={c.recording.mode!r}: a fleet records to a file (fleet.rrd, "
                "recording.mode=file) or not at all (off)"
            )
        if c.fleet.nthread < 0:
            raise ValueError(f"fleet.nthread must be >= 0 (0: all CPUs), got {c.fleet.nthread}")
        if needs_truth(setup.controller):
            raise ValueError(
                f"controller.kind={c.controller.kind!r} (the oracle) needs each plant's truth "
                "channel; a fleet runs model-free controllers only"
            )
        controller = make_controller(
            c.controller,
            relative_degree=c.plant.relative_degree,
            dt=c.sim.control_period,
            u_limits=setup.plant.ctrl_range,
            nsim=len(rows),
        )
    except (ValueError, TypeError, OmegaConfBaseException) as exc:
        raise SettingError(_setting_message(exc)) from exc
    _refuse_occupied(Path(out_dir), bool(getattr(c, "overwrite", False)))
    progress = not quiet
    plants = build_plants(c, params, rows, progress=progress)
    bar = _bar(n, f"fleet of {len(rows)}", unit="step") if progress else None
    last = [0]

    def advance_bar(k: int) -> None:
        if bar is not None:
            bar.update(k - last[0])
            last[0] = k

    try:
        out = simulate_fleet(
            plants,
            controller,
            reference=setup.reference,
            disturbance=setup.disturbance,
            nthread=c.fleet.nthread,
            divergence_bound=c.metrics.divergence_bound,
            progress=advance_bar,
        )
    finally:
        if bar is not None:
            bar.close()
    vary = list(c.fleet.vary)
    runs = _runs(out, rows, params, c, vary)
    meta = {
        "experiment": c.name,
        "plant": c.plant.name,
        "controller": c.controller.kind,
        "sensor": c.sensor.name,
        "nsim": c.fleet.nsim,
        "vary": vary,
        "spread": c.fleet.spread,
        "fleet_seed": c.fleet.seed,
        "t_start": c.metrics.t_start,
        "unit": out.unit,
        "m_e": m_e,
        "m_e_setting": m_e_setting,
        "compiled": bool(out.compiled),
        "config_digest": _config_digest(c),
        "recording": c.recording.mode == "file",
        "loop_wall_s": float(out.loop_wall_s),
        "sim_steps": int(out.stop.sum()),
    }
    shard = {
        "index": c.fleet.shard,
        "num_shards": c.fleet.num_shards,
        "rows": [rows.start, rows.stop],
    }
    arrays = {
        "index": np.asarray(rows, dtype=np.int64),
        "time": out.time,
        "reference": out.reference,
        "y": out.y,
        "x_true": out.x_true,
        "u": out.outputs[:, :, 0],
        "stop": out.stop,
        "status": out.status,
        "diverged_at": out.diverged_at,
        **{f"param_{k}": np.array([params[i][k] for i in rows]) for k in vary},
    }
    summary = _write(
        Path(out_dir),
        runs,
        meta,
        arrays,
        shard if c.fleet.num_shards > 1 else None,
        record=out.error is None,
    )
    if out.error is not None:
        if not quiet:
            print(
                f"interrupted: {summary['interrupted']} of {len(rows)} plants stopped; the "
                f"recorded steps are in {Path(out_dir).resolve() / 'fleet.npz'} "
                "(fleet.json status interrupted)",
                file=sys.stderr,
            )
        raise out.error
    if not quiet:
        where = Path(out_dir).resolve()
        part = f" (shard {c.fleet.shard} of {c.fleet.num_shards})" if c.fleet.num_shards > 1 else ""
        print(f"fleet of {len(rows)} x {c.name} ({c.plant.name}){part}, {where}")
        print(format_fleet(summary))
    return summary


def _write(out_dir: Path, runs, meta, arrays, shard, *, record: bool = True) -> dict:
    """fleet.npz, fleet.png, fleet.rrd (a whole fleet, recording.mode=file, ``record``),
    then fleet.json (each atomically); return the summary."""
    out_dir.mkdir(parents=True, exist_ok=True)
    summary = summarize(runs, meta)
    with atomic_write(out_dir / "fleet.npz") as tmp:
        np.savez(tmp, **arrays)
    _figure(runs, meta, out_dir / "fleet.png")
    if record and shard is None and meta.get("recording"):
        from rhonn_mj.recording.fleet_recording import record_fleet

        record_fleet(
            out_dir / "fleet.rrd",
            time=arrays["time"],
            reference=arrays["reference"],
            x1=arrays["x_true"][:, :, 0],
            stop=arrays["stop"],
            index=arrays["index"],
            worst=[w["index"] for w in summary["worst"]],
            summary=summary,
            name=f"fleet {meta['experiment']}",
        )
    doc = {"status": summary["status"], "summary": summary, "runs": runs}
    if shard is not None:
        doc["shard"] = shard
        doc["meta"] = meta  # what gather needs to rebuild the summary
    write_text(out_dir / "fleet.json", json.dumps(doc, indent=2, allow_nan=False) + "\n")
    return summary


def _figure(runs, meta, path: Path) -> None:
    """RMS and max tracking error of every plant against each varied parameter (log
    scales; diverged plants marked at the top), or their histogram if none is varied."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    vary = meta["vary"]
    ok = [r for r in runs if r["status"] == "ok" and r["rms_tracking_error"] is not None]
    bad = [r for r in runs if r["status"] == "diverged"]
    ncols = max(1, len(vary))
    fig, axes = plt.subplots(1, ncols, figsize=(4.2 * ncols, 3.6), squeeze=False)
    n_poor = sum(r.get("tracking") == "poor" for r in ok)
    poor = f", {n_poor} tracking poor" if n_poor else ""
    title = (
        f"{meta['experiment']}: {meta['controller']} on {len(runs)} x {meta['plant']} "
        f"({len(bad)} diverged{poor})"
    )
    unit = f" [{meta['unit']}]" if meta.get("unit") else ""
    m_e = meta.get("m_e")
    for ax, name in zip(axes[0], vary or [None], strict=True):
        if name is None:
            values = [r["rms_tracking_error"] for r in ok]
            if values:
                ax.hist(values, bins=min(30, max(5, len(values) // 4)))
            ax.set_xlabel(f"RMS tracking error{unit}")
            ax.set_ylabel("plants")
            continue
        x = [r["parameters"][name] for r in ok]
        ax.scatter(x, [r["rms_tracking_error"] for r in ok], s=8, label="RMS error")
        ax.scatter(x, [r["max_tracking_error"] for r in ok], s=8, marker="^", label="max error")
        if m_e is not None:
            ax.axhline(m_e, color="k", lw=0.8, ls="--", label=f"M_e = {m_e:g}")
        if bad:
            top = max([r["max_tracking_error"] for r in ok] or [1.0]) * 2
            ax.scatter(
                [r["parameters"][name] for r in bad],
                [top] * len(bad),
                marker="x",
                color="red",
                label="diverged",
            )
        _scale(ax.set_xscale, [r["parameters"][name] for r in runs])
        _scale(
            ax.set_yscale,
            [r["max_tracking_error"] for r in ok] + [r["rms_tracking_error"] for r in ok],
        )
        for axis, scale in ((ax.xaxis, ax.get_xscale()), (ax.yaxis, ax.get_yscale())):
            plain = matplotlib.ticker.FormatStrFormatter("%g")
            axis.set_major_formatter(plain)
            if scale == "log":  # label 2 and 5 between the decades too
                axis.set_minor_locator(matplotlib.ticker.LogLocator(subs=(2.0, 5.0)))
                axis.set_minor_formatter(plain)
            else:
                axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel(name)
        ax.set_ylabel(f"error after t = {meta['t_start']:g} s{unit}")
        ax.grid(True, which="both", alpha=0.3)
    if axes[0][0].get_legend_handles_labels()[0]:  # none for a fleet stopped before a step
        axes[0][0].legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    with atomic_write(path) as tmp:
        fig.savefig(tmp, dpi=110)
    plt.close(fig)


def _scale(setter, values) -> None:
    """Log scale for positive values spread over more than a factor 10, else linear."""
    v = np.asarray([x for x in values if x is not None], dtype=float)
    if v.size and np.all(v > 0) and v.max() > 10 * v.min():
        setter("log")


def format_fleet(summary: dict) -> str:
    """A few lines a person reads: counts, percentiles, the worst plants."""

    def g(v):
        return "n/a" if v is None else f"{v:.4g}"

    unit = summary.get("unit") or ""
    poor = summary.get("poor")
    lines = [
        f"  plants        {summary['nsim']} ({summary['ok']} ok"
        + (f", {poor} of them tracking POOR" if poor else "")
        + f", {summary['diverged']} diverged"
        + (f", {summary['interrupted']} interrupted" if summary.get("interrupted") else "")
        + ")",
    ]
    if summary["m_e"] is not None:
        lines.append(
            f"  out of M_e    {summary['out_of_m_e']} (M_e = {summary['m_e']:g}, "
            f"{summary['m_e_setting']})"
        )
    for key in ("rms_tracking_error", "max_tracking_error"):
        p = summary[key]
        if p:
            lines.append(
                f"  {key.split('_')[0]:<4} error    p50 {g(p['p50'])}  p90 {g(p['p90'])}  "
                f"p99 {g(p['p99'])}  max {g(p['max'])}" + (f"  [{unit}]" if unit else "")
            )
    for r in summary["worst"]:
        state = r["status"] if r["status"] != "ok" else f"max {g(r['max_tracking_error'])}"
        if r.get("tracking") == "poor":
            state += " (tracking POOR)"
        if r["status"] != "ok" and r["diverged_at"] is not None:
            state += f" at t = {r['diverged_at']:.3f} s"
        params = ", ".join(f"{k}={v:.4g}" for k, v in r["parameters"].items())
        lines.append(f"  worst #{r['index']:<5} {state}  {params}")
    lines.append(
        f"  loop wall     {summary['loop_wall_s']:.3f} s "
        f"({summary['loop_s_per_sim_step'] * 1e6:.3f} us per plant step)"
    )
    return "\n".join(lines)


def _load_shard(d) -> tuple[Path, dict]:
    """One shard's ``fleet.json``, checked; ValueError naming the file otherwise."""
    path = Path(d) / "fleet.json"
    if not path.is_file():
        raise ValueError(f"gather: no fleet.json in {d}")
    try:
        doc = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise ValueError(f"gather: {path}: not a readable fleet.json ({first})") from None
    if not isinstance(doc, dict) or "runs" not in doc:
        raise ValueError(f"gather: {path}: not a fleet.json of rhonn-fleet (no runs)")
    if "shard" not in doc:
        raise ValueError(f"gather: {path} is not a shard (fleet.num_shards was 1)")
    shard, meta = doc.get("shard"), doc.get("meta")
    types = {"config_digest": str, "loop_wall_s": int | float, "sim_steps": int, "compiled": bool}
    if (
        not isinstance(shard, dict)
        or not isinstance(shard.get("index"), int)
        or not isinstance(shard.get("num_shards"), int)
        or not isinstance(meta, dict)
        or any(not isinstance(meta.get(k), t) for k, t in types.items())
        or not isinstance(doc["runs"], list)
    ):
        raise ValueError(f"gather: {path}: a shard's fleet.json lacks its shard or meta entries")
    status = doc.get("status", doc.get("summary", {}).get("status"))
    if status == "interrupted":
        raise ValueError(
            f"gather: {path}: shard {shard['index']} was interrupted; run it again first"
        )
    return Path(d), doc


def _load_arrays(d: Path) -> dict:
    path = d / "fleet.npz"
    try:
        with np.load(path) as data:
            return {k: data[k] for k in data.files}
    except FileNotFoundError:
        raise ValueError(f"gather: no fleet.npz in {d} (beside its fleet.json)") from None
    except Exception as exc:  # a truncated or foreign file
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise ValueError(f"gather: {path}: not a readable fleet.npz ({first})") from None


def gather(directories, out_dir=".", *, quiet: bool = False) -> dict:
    """Join the outputs of a sharded fleet's jobs into the files one job would write.

    ``directories`` hold one shard's ``fleet.json``/``fleet.npz`` each (any order).
    Raises ValueError, naming the file, when they are not the shards of one fleet
    (another config, a shard missing, twice or interrupted), a file is missing or
    unreadable, or ``out_dir`` already holds results.
    """
    docs = [_load_shard(d) for d in directories]
    if not docs:
        raise ValueError("gather: no shard directories given")
    digests = {doc["meta"]["config_digest"] for _, doc in docs}
    if len(digests) != 1:
        raise ValueError("gather: the shards come from different fleets (configs differ)")
    num = {doc["shard"]["num_shards"] for _, doc in docs}
    if len(num) != 1:
        raise ValueError("gather: the shards disagree on fleet.num_shards")
    n = num.pop()
    found = sorted(doc["shard"]["index"] for _, doc in docs)
    if found != list(range(n)):
        missing = sorted(set(range(n)) - set(found))
        twice = sorted({i for i in found if found.count(i) > 1})
        raise ValueError(
            f"gather: need shards 0..{n - 1} once each; missing {missing}, repeated {twice}"
        )
    docs.sort(key=lambda item: item[1]["shard"]["index"])
    parts = [_load_arrays(d) for d, _ in docs]
    for (d, _), p in zip(docs, parts, strict=True):
        if set(p) != set(parts[0]):
            raise ValueError(f"gather: {d / 'fleet.npz'} holds other arrays than the first shard's")
    out = Path(out_dir)
    found_out = tool_outputs(out)
    if found_out:
        raise ValueError(
            f"gather: --out {str(out)!r} already holds results ({', '.join(found_out)}); "
            "choose another directory"
        )
    runs = [r for _, doc in docs for r in doc["runs"]]
    meta = dict(docs[0][1]["meta"])
    meta["loop_wall_s"] = sum(doc["meta"]["loop_wall_s"] for _, doc in docs)
    meta["sim_steps"] = sum(doc["meta"]["sim_steps"] for _, doc in docs)
    meta["compiled"] = all(doc["meta"]["compiled"] for _, doc in docs)
    arrays = {}
    try:
        for key in parts[0]:
            if key in ("time", "reference"):
                arrays[key] = parts[0][key]
            else:
                arrays[key] = np.concatenate([p[key] for p in parts], axis=0)
    except ValueError as exc:
        raise ValueError(f"gather: the shards' fleet.npz do not fit together ({exc})") from None
    with claimed(out, what="rhonn-fleet --gather"):
        summary = _write(out, runs, meta, arrays, None)
    if not quiet:
        print(f"fleet of {summary['nsim']} from {n} shards, {out.resolve()}")
        print(format_fleet(summary))
    return summary
