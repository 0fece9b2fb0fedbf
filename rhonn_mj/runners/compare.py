"""Every controller on the same loop, plants and sensors: the comparison table.

:func:`run_comparison` runs a grid in one process (start-up paid once): for each plant
family, each of its cases (an experiment, optionally with a poor prior of g), plants and
sensors, every controller preset of the family, with recording off and the truth f, g
not evaluated (the table needs neither). It writes, into ``out_dir``:

- ``comparison.csv``: one row per run, the columns of :data:`COLUMNS`;
- ``comparison.md``: per family and sensor, one table of RMS tracking error (rows:
  controller presets, columns: cases and plants), the oracle marked as such;
- ``comparison.png``: who wins where, a heatmap per family and sensor of each cell's RMS
  error as a multiple of its column's best, drawn from the CSV's rows
  (:mod:`rhonn_mj.runners.compare_figure`, colours of :mod:`rhonn_mj.palette`).

A run that fails to build (a setting a controller cannot take on that plant, e.g. the
oracle where the truth channel cannot give f and g) or diverges gets its row with that
status and the comparison goes on. A run that ended ok but tracked poorly (``tracking``,
:mod:`rhonn_mj.sim.metrics`) shows its error marked ``POOR`` in the tables. Errors are
shown in the family's ``unit`` (mrad, deg, rad for a hinge; mm, um, m for a slide).

The poor-prior case sets each controller's own prior of the input gain g to the case's
``nominal_g`` (the setting the class names in ``nominal_gain``: the RHONN's ``g_init``,
ADRC's and PID's ``b0``, HGO-FL's ``g0``; the oracle has none and is unchanged).
"""

from __future__ import annotations

import csv
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List  # noqa: UP035 (OmegaConf 2.3 types nested nodes by these)

from rhonn_mj.control.registry import controller_class
from rhonn_mj.runners.compare_figure import draw as draw_figure
from rhonn_mj.runners.experiment import build
from rhonn_mj.sim.metrics import compute_metrics
from rhonn_mj.sim.protocols import needs_truth
from rhonn_mj.sim.units import SCALES
from rhonn_mj.sim.units import scale as unit_scale

__all__ = ["ComparePreset", "CompareCase", "CompareFamily", "CompareConfig", "run_comparison"]

#: Columns of comparison.csv.
COLUMNS = (
    "controller",
    "preset",
    "overrides",
    "budget",
    "oracle",
    "family",
    "plant",
    "experiment",
    "case",
    "sensor",
    "status",
    "tracking",
    "unit",
    "rms_tracking_error",
    "max_tracking_error",
    "rms_u",
    "u_total_variation_per_s",
    "saturation_fraction",
    "supervisor_active_fraction",
    "loop_s_per_step",
    "message",
)


@dataclass
class ComparePreset:
    """A controller preset (``conf/controller/<preset>.yaml``) of kind ``kind``, and the
    overrides it needs."""

    kind: str = "???"
    preset: str = "???"
    overrides: list[str] = field(default_factory=list)
    budget: int | None = None  # the Optuna trials that chose the overrides (equal budget)


@dataclass
class CompareCase:
    """A case: an experiment preset, and optionally every controller's prior of g set to
    ``nominal_g`` (the poor-initial-estimate case)."""

    name: str = "???"
    experiment: str = "???"
    nominal_g: float | None = None


@dataclass
class CompareFamily:
    """Plants that share one controller setting per kind (never retuned per plant)."""

    plants: list[str] = field(default_factory=list)
    cases: List[CompareCase] = field(default_factory=list)  # noqa: UP006
    controllers: List[ComparePreset] = field(default_factory=list)  # noqa: UP006
    unit: str = "mrad"


@dataclass
class CompareBudget:
    """The equal-budget tuning of :mod:`rhonn_mj.runners.equal_budget`: ``n_trials``
    Optuna trials for every tune preset of ``tune[family]``, seen through ``sensor``."""

    n_trials: int = 30
    sensor: str = "encoder"
    tune: Dict[str, List[str]] = field(default_factory=dict)  # noqa: UP006


@dataclass
class CompareConfig:
    """``conf/compare.yaml``: the grid; ``overrides`` go to every run (e.g. a short
    ``sim.duration`` for a smoke test); ``tuned``, a ``tuned.yaml`` of
    ``experiments/equal_budget.py`` whose settings join the grid as rows of their own."""

    families: Dict[str, CompareFamily] = field(default_factory=dict)  # noqa: UP006
    sensors: list[str] = field(default_factory=lambda: ["ideal", "encoder", "cheap"])
    overrides: list[str] = field(default_factory=list)
    budget: CompareBudget = field(default_factory=CompareBudget)
    tuned: str | None = None


def add_tuned(config: CompareConfig, conf_dirs: Sequence[Path] | None = None) -> dict | None:
    """Append the entries of ``config.tuned`` (if set) to their families' controllers;
    returns the loaded file (None if unset). ``conf_dirs``: where its controller presets
    are found (default: the shipped config dir)."""
    if config.tuned is None:
        return None
    from rhonn_mj.runners.equal_budget import load_tuned

    tuned = load_tuned(config.tuned, conf_dirs)
    for family, entries in tuned["families"].items():
        if family not in config.families:
            raise ValueError(f"tuned: family {family!r} is not in compare.families")
        for e in entries:
            config.families[family].controllers.append(
                ComparePreset(
                    kind=e["kind"],
                    preset=e["preset"],
                    overrides=list(e["overrides"]),
                    budget=int(tuned["n_trials"]),
                )
            )
    return tuned


def _check(config: CompareConfig) -> None:
    if not config.families:
        raise ValueError("compare.families is empty: nothing to compare")
    for name, family in config.families.items():
        if family.unit not in SCALES:
            raise ValueError(
                f"compare.families.{name}.unit must be one of {sorted(SCALES)}, got {family.unit!r}"
            )
        for preset in family.controllers:
            controller_class(preset.kind)  # an unknown kind lists the known ones
        if not (family.plants and family.cases and family.controllers):
            raise ValueError(f"compare.families.{name} needs plants, cases and controllers")


def _cells(config: CompareConfig):
    for fname, family in config.families.items():
        for case in family.cases:
            for plant in family.plants:
                for sensor in config.sensors:
                    for preset in family.controllers:
                        yield fname, family, case, plant, sensor, preset.kind, preset


def _overrides(case, plant, sensor, kind, preset, extra) -> list[str]:
    out = [
        f"experiment={case.experiment}",
        f"plant={plant}",
        f"sensor={sensor}",
        f"controller={preset.preset}",
        *preset.overrides,
        "recording=off",
        *extra,
    ]
    setting = controller_class(kind).nominal_gain
    if case.nominal_g is not None and setting:
        out.append(f"controller.{setting}={case.nominal_g}")
    return out


def run_comparison(
    config: CompareConfig,
    *,
    compose: Callable[[list[str]], object],
    out_dir: str | Path = ".",
    quiet: bool = False,
    conf_dirs: Sequence[Path] | None = None,
) -> list[dict]:
    """Run the grid of ``config``; ``compose(overrides)`` returns a run's config;
    ``conf_dirs`` are the config dirs (shipped and the user's) a ``tuned`` file's presets
    are checked in.

    Returns the rows written to ``comparison.csv``.
    """
    tuned = add_tuned(config, conf_dirs)
    _check(config)
    cells = list(_cells(config))
    rows = []
    start = time.perf_counter()
    for i, (fname, family, case, plant, sensor, kind, preset) in enumerate(cells):
        row = dict(
            controller=kind,
            preset=preset.preset,
            overrides=" ".join(preset.overrides),
            budget=preset.budget or "",
            oracle=needs_truth(controller_class(kind)),
            family=fname,
            plant=plant,
            experiment=case.experiment,
            case=case.name,
            sensor=sensor,
        )
        try:
            cfg = compose(_overrides(case, plant, sensor, kind, preset, config.overrides))
            setup = build(cfg)
            if setup.controller.kind != kind:
                raise ValueError(
                    f"preset {preset.preset!r} is of kind {setup.controller.kind!r}, listed "
                    f"under {kind!r}"
                )
            result = setup.simulate(truth=False)
            metrics = compute_metrics(
                result,
                t_start=setup.config.metrics.t_start,
                sim_time_s=setup.config.sim.duration,
                **setup.config.metrics.verdict(),
            )
            _factor(metrics, family.unit)  # a family is shown in a unit of its plants'
            row.update({k: metrics.get(k) for k in COLUMNS if k in metrics and k != "controller"})
            row["message"] = "" if result.error is None else repr(result.error)
            if result.error is not None and not isinstance(result.error, Exception):
                raise result.error  # Ctrl-C: stop the comparison
        except ValueError as exc:  # a setting this controller cannot take here
            row.update(status="error", message=str(exc).splitlines()[0])
        rows.append(row)
        if not quiet:
            shown = f"{_value(row, family.unit)} {family.unit}" if row["status"] == "ok" else ""
            print(
                f"[{i + 1}/{len(cells)}] {fname} {case.name} {plant} {sensor} "
                f"{preset.preset}: {row['status']} {shown}",
                file=sys.stderr,
                flush=True,
            )
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _write_csv(rows, out / "comparison.csv")
    (out / "comparison.md").write_text(_markdown(rows, config, tuned))
    draw_figure(rows, out / "comparison.png", {n: f.unit for n, f in config.families.items()})
    if not quiet:
        print(f"{len(rows)} runs in {time.perf_counter() - start:.1f} s -> {out.resolve()}")
    return rows


def _write_csv(rows: list[dict], path: Path) -> None:
    tmp = path.with_suffix(".csv.tmp")
    with tmp.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: row.get(k, "") for k in COLUMNS})
    tmp.replace(path)


def _label(row: dict) -> str:
    """``kind (preset, overrides)``: one label per setting, so two settings of one preset
    (e.g. with another relative degree) are two rows of the tables; a tuned setting is
    ``kind (tuned: N trials)`` (its values are in the CSV and the equal-budget table)."""
    if row.get("budget"):
        return f"{row['controller']} ({row['preset']}, tuned: {row['budget']} trials)"
    setting = [row["preset"]] if row["preset"] != row["controller"] else []
    if row.get("overrides"):
        setting.append(row["overrides"])
    name = row["controller"] + (f" ({', '.join(setting)})" if setting else "")
    return name + (" [oracle: true state and model]" if row["oracle"] else "")


def _factor(row: dict, shown: str) -> float:
    """The factor from the row's unit to ``shown`` (a row of unknown unit, from a plant
    that does not say, is taken to be in the base unit of ``shown``)."""
    return unit_scale(row.get("unit") or SCALES[shown][0], shown)


def _value(row: dict, shown: str) -> str:
    if row["status"] != "ok":
        return row["status"]
    text = f"{row['rms_tracking_error'] * _factor(row, shown):.3g}"
    if row.get("saturation_fraction") and row["saturation_fraction"] > 0.02:
        text += f" ({row['saturation_fraction']:.0%} sat.)"
    if row.get("tracking") == "poor":
        text += " POOR"
    return text


def _panel(rows: list[dict], family: str, sensor: str) -> tuple[list[str], dict]:
    """The controller labels of one family and sensor, in row order, and its runs by
    ``(label, case, plant)``."""
    labels, cell = [], {}
    for r in rows:
        if r["family"] == family and r["sensor"] == sensor:
            label = _label(r)
            if label not in labels:
                labels.append(label)
            cell.setdefault((label, r["case"], r["plant"]), r)
    return labels, cell


def _markdown(rows: list[dict], config: CompareConfig, tuned: dict | None = None) -> str:
    parts = [
        "# Comparison: RMS tracking error after the transient, by controller",
        "",
        "Every controller sees the same sensed output through the same sensor, at the same "
        "control period and input limits. The oracle (computed torque on the true state and "
        "model, with the presets' error poles) is a reference, not a competitor, and not a "
        "bound: a controller with faster error poles can track closer. In brackets: thrust or "
        "torque saturated more than 2 % of the time. POOR: the run ended ok but did not track "
        "(`tracking: poor`: an RMS error of the order of the reference's own deviation, or "
        "the input saturated most of the run; docs/status.md).",
        "",
    ]
    for fname, family in config.families.items():
        columns = [(c.name, p) for c in family.cases for p in family.plants]
        for sensor in config.sensors:
            parts += [f"## {fname}, sensor {sensor} [{family.unit}]", ""]
            header = [f"{case} / {plant}" for case, plant in columns]
            parts.append("| controller | " + " | ".join(header) + " |")
            parts.append("|---|" + "---|" * len(columns))
            labels, cell = _panel(rows, fname, sensor)
            for label in labels:
                cells = [
                    _value(cell[label, case, plant], family.unit)
                    if (label, case, plant) in cell
                    else ""
                    for case, plant in columns
                ]
                parts.append(f"| {label} | " + " | ".join(cells) + " |")
            parts.append("")
    if tuned:
        parts += _budget_table(rows, config, tuned)
    return "\n".join(parts)


def _budget_table(rows: list[dict], config: CompareConfig, tuned: dict) -> list[str]:
    """Per family: each tuned kind's mean RMS error over the plants in the case it was
    tuned on, at the budget's sensor, beside its hand-set preset's, and the values."""
    n, sensor = tuned["n_trials"], tuned["sensor"]
    parts = [
        f"## Equal budget: every controller tuned with {n} Optuna trials (sensor {sensor})",
        "",
        "Each row's kind was tuned by `experiments/equal_budget.py` on the case named, "
        "one setting for the family's plants (objective: the mean RMS error over them); "
        "the hand-set preset is the preset whose settings the search replaces (the search "
        "does not start from it). Mean RMS error over the plants; 'tuned' is not 'best "
        "possible': it is what the same search finds.",
        "",
    ]
    for fname, entries in tuned["families"].items():
        family = config.families[fname]
        cases = {c.experiment: c.name for c in family.cases if c.nominal_g is None}
        parts += [
            f"### {fname} [{family.unit}]",
            "",
            "| controller | case | hand-set preset | tuned | tuned settings |",
            "|---|---|---|---|---|",
        ]
        for e in entries:
            case = cases.get(e["experiment"])
            hand = [r for r in rows if r["overrides"] == "" and not r.get("budget")]
            setting = " ".join(e["overrides"])
            tuned_rows = [r for r in rows if r.get("budget") == n and r["overrides"] == setting]
            where = dict(family=fname, sensor=sensor, case=case, kind=e["kind"], preset=e["preset"])
            settings = ", ".join(_setting(o) for o in e["overrides"])
            parts.append(
                f"| {e['kind']} | {case} | {e['preset']}: "
                f"{_mean_rms(hand, family.unit, **where)} | "
                f"{_mean_rms(tuned_rows, family.unit, **where)} | {settings} |"
            )
        parts.append("")
    return parts


def _setting(override: str) -> str:
    """``controller.gamma1=181807.36...`` as ``gamma1 = 1.818e+05`` (a number to 4
    digits, anything else as it is)."""
    key, _, value = override.partition("=")
    try:
        value = f"{float(value):.4g}"
    except ValueError:
        pass
    return f"{key.removeprefix('controller.')} = {value}"


def _mean_rms(rows, shown, *, family, sensor, case, kind, preset) -> str:
    """The mean RMS error (in unit ``shown``) of the runs of ``rows`` in one family,
    sensor and case of one preset; ``not ok`` if any did not end ok, ``-`` if there are
    none; marked POOR if any tracked poorly."""
    sel = [
        r
        for r in rows
        if (r["family"], r["sensor"], r["case"], r["controller"], r["preset"])
        == (family, sensor, case, kind, preset)
    ]
    if not sel:
        return "-"
    if any(r["status"] != "ok" for r in sel):
        return "not ok"
    mean = sum(r["rms_tracking_error"] * _factor(r, shown) for r in sel) / len(sel)
    return f"{mean:.3g}" + (" POOR" if any(r.get("tracking") == "poor" for r in sel) else "")
