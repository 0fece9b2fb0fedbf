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
- ``comparison.rows.jsonl``: the rows as they finish (:data:`ROWS_FILE`), appended and
  flushed one by one after a header naming the grid (:func:`grid_digest`).

Nothing finished is lost: each row is appended to the rows file, and ``comparison.csv``
rewritten atomically, as soon as its run ends; the tables and the figure are written at
the end and when the comparison is stopped (Ctrl-C, SIGTERM: the exception is then
re-raised). ``resume=True`` runs only the cells of the same grid the rows file does not
hold yet; a rows file of another grid is refused. An output directory that holds any
tool's results (:func:`rhonn_mj.files.tool_outputs`) is refused otherwise, and one that a
live process writes into (:func:`rhonn_mj.files.claimed`) always.

Bad input is an error before any run: an unknown controller kind, a plant, sensor,
experiment or controller preset that does not exist, an override (the grid's, a
preset's, a tuned file's) of a key that is no setting (named with the file it is in).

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
import dataclasses
import hashlib
import json
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List  # noqa: UP035 (OmegaConf 2.3 types nested nodes by these)

from hydra.experimental.callback import Callback

from rhonn_mj.control.registry import controller_class
from rhonn_mj.files import (
    DirectoryInUse,
    atomic_write,
    claim_directory,
    claimed,
    release_directory,
    terminate_as_interrupt,
    tool_outputs,
    write_text,
)
from rhonn_mj.runners.compare_figure import draw as draw_figure
from rhonn_mj.runners.exit_status import EXIT_CODES, guarded, report_setting_error
from rhonn_mj.runners.experiment import build
from rhonn_mj.sim.metrics import compute_metrics
from rhonn_mj.sim.protocols import needs_truth
from rhonn_mj.sim.units import SCALES
from rhonn_mj.sim.units import scale as unit_scale

__all__ = [
    "ComparePreset",
    "CompareCase",
    "CompareFamily",
    "CompareConfig",
    "ROWS_FILE",
    "grid_digest",
    "not_ok",
    "run_comparison",
]

#: The rows as they finish: a header line, then one JSON row per line.
ROWS_FILE = "comparison.rows.jsonl"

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
    resume: bool = False  # run only the cells a stopped comparison of this grid lacks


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
            raise ValueError(
                f"tuned: {str(config.tuned)!r}: family {family!r} is not in compare.families "
                f"({', '.join(config.families)})"
            )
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
    if not config.sensors:
        raise ValueError("compare.sensors is empty: name sensor presets (conf/sensor/)")
    for name, family in config.families.items():
        if family.unit not in SCALES:
            raise ValueError(
                f"compare.families.{name}.unit must be one of {sorted(SCALES)}, got {family.unit!r}"
            )
        for k, preset in enumerate(family.controllers):
            try:
                controller_class(preset.kind)  # an unknown kind lists the known ones
            except ValueError as exc:
                where = "tuned: kind" if preset.budget else f"controllers[{k}].kind"
                raise ValueError(f"compare.families.{name}.{where}: {exc}") from None
        for k, case in enumerate(family.cases):
            g = case.nominal_g
            if g is not None and not (isinstance(g, int | float) and math.isfinite(g) and g > 0):
                raise ValueError(
                    f"compare.families.{name}.cases[{k}].nominal_g must be a finite number "
                    f"> 0 (a prior of the input gain g) or null, got {g}"
                )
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


def grid_digest(config: CompareConfig) -> str:
    """A hash of the grid (families with their tuned rows, sensors, overrides): a rows
    file is resumed only by the grid that wrote it."""
    grid = dataclasses.asdict(config)
    grid.pop("tuned", None)
    grid.pop("resume", None)
    grid.pop("budget", None)
    return hashlib.sha256(json.dumps(grid, sort_keys=True, default=str).encode()).hexdigest()[:16]


def _key(fname, case, plant, sensor, preset) -> str:
    """A cell's name in the rows file."""
    setting = " ".join(preset.overrides)
    return f"{fname}|{case.name}|{plant}|{sensor}|{preset.kind}|{preset.preset}|{setting}|" + str(
        preset.budget or ""
    )


def _first_line(exc: BaseException) -> str:
    lines = str(exc).strip().splitlines()
    return lines[0] if lines else type(exc).__name__


def _preset_names(conf_dirs, group: str) -> list[str]:
    from rhonn_mj.runners.equal_budget import _presets

    return _presets(conf_dirs, group)


def _check_presets(config: CompareConfig, conf_dirs, compose, tuned_path) -> None:
    """Before any run: every plant, sensor, experiment and controller preset exists, and
    every override composes (the grid's, a preset's, a tuned file's, named)."""
    known = {g: _preset_names(conf_dirs, g) for g in ("plant", "sensor", "experiment")}
    known["controller"] = _preset_names(conf_dirs, "controller")

    def need(group, name, where):
        if name not in known[group]:
            raise ValueError(
                f"{where}: no {group} preset {name!r}; known: {', '.join(known[group])}"
            )

    for sensor in config.sensors:
        need("sensor", sensor, "compare.sensors")
    for fname, family in config.families.items():
        for plant in family.plants:
            need("plant", plant, f"compare.families.{fname}.plants")
        for k, case in enumerate(family.cases):
            need("experiment", case.experiment, f"compare.families.{fname}.cases[{k}].experiment")
        for k, preset in enumerate(family.controllers):
            where = (
                f"tuned: {tuned_path!r}: families.{fname} ({preset.preset})"
                if preset.budget
                else f"compare.families.{fname}.controllers[{k}].preset"
            )
            need("controller", preset.preset, where)
    # one composition per setting that carries overrides (a mistyped key fails there)
    checks = []
    if config.overrides:
        checks.append(("compare.overrides", None))
    for fname, family in config.families.items():
        for k, preset in enumerate(family.controllers):
            if preset.overrides:
                where = (
                    f"tuned: {tuned_path!r}: families.{fname} ({preset.preset}) overrides"
                    if preset.budget
                    else f"compare.families.{fname}.controllers[{k}].overrides"
                )
                checks.append((where, (fname, family, preset)))
    for where, entry in checks:
        if entry is None:
            fname, family = next(iter(config.families.items()))
            preset = family.controllers[0]
        else:
            fname, family, preset = entry
        case, plant = family.cases[0], family.plants[0]
        try:
            compose(
                _overrides(case, plant, config.sensors[0], preset.kind, preset, config.overrides)
            )
        except Exception as exc:  # Hydra's: a key that is no setting, a bad value
            raise ValueError(f"{where}: {_setting_of(exc)}") from None


def _setting_of(exc: BaseException) -> str:
    key = getattr(exc.__cause__, "full_key", None)
    text = _first_line(exc)
    return f"{key}: {text}" if key and str(key) not in text else text


def _read_rows(path: Path, digest: str) -> dict[str, dict]:
    """The finished rows of ``path`` by cell; ValueError if another grid wrote it."""
    rows: dict[str, dict] = {}
    lines = path.read_text().splitlines()
    try:
        header = json.loads(lines[0]) if lines else {}
    except ValueError:
        header = {}
    if not isinstance(header, dict) or header.get("grid") != digest:
        raise ValueError(
            f"resume=true: {str(path)!r} holds the rows of another comparison grid "
            f"(grid {header.get('grid') if isinstance(header, dict) else None!r}, this one "
            f"{digest!r}); choose another hydra.run.dir"
        )
    for line in lines[1:]:
        try:
            item = json.loads(line)
        except ValueError:  # the last line of a process killed while writing it
            continue
        if isinstance(item, dict) and "cell" in item and "row" in item:
            rows[item["cell"]] = item["row"]
    return rows


def _append(path: Path, item: dict) -> None:
    with path.open("a") as f:
        f.write(json.dumps(item) + "\n")
        f.flush()
        os.fsync(f.fileno())


def refuse_occupied(out: Path, resume: bool) -> None:
    """ValueError if ``out`` holds any tool's results (with ``resume``: any but a
    comparison's)."""
    found = tool_outputs(out)
    if resume:
        others = [f for f in found if f not in tool_outputs(out, ["compare"])]
        if others:
            raise ValueError(
                f"resume=true: the output directory {str(out)!r} holds other results "
                f"({', '.join(others)}); resume a comparison in its own directory"
            )
    elif found:
        raise ValueError(
            f"the output directory {str(out)!r} already holds results ({', '.join(found)}); "
            "choose another hydra.run.dir, or pass resume=true to finish a comparison "
            "stopped there"
        )


class CompareGuard(Callback):
    """``conf/compare.yaml``'s Hydra callback (compare, equal budget): claims the output
    directory and refuses an occupied one before Hydra writes ``.hydra/`` into it (so a
    refused command never replaces the config of the results already there)."""

    @guarded
    def on_run_start(self, config, **kwargs) -> None:
        out = Path(config.hydra.run.dir)
        try:
            refuse_occupied(out, bool(config.get("resume", False)))
            claim_directory(out, what="rhonn-compare", check_parents=True)
        except (ValueError, DirectoryInUse) as exc:
            report_setting_error(exc)
            sys.exit(EXIT_CODES["setting"])

    def on_run_end(self, config, **kwargs) -> None:
        release_directory(Path(config.hydra.run.dir))


def _prepare(out: Path, digest: str, n: int, resume: bool) -> dict[str, dict]:
    """Refuse an occupied ``out`` (or, with ``resume``, one of another grid); return the
    finished rows to keep, and start the rows file."""
    refuse_occupied(out, resume)
    rows_file = out / ROWS_FILE
    if resume and rows_file.is_file():
        return _read_rows(rows_file, digest)
    write_text(rows_file, json.dumps({"grid": digest, "cells": n}) + "\n")
    return {}


def run_comparison(
    config: CompareConfig,
    *,
    compose: Callable[[list[str]], object],
    out_dir: str | Path = ".",
    quiet: bool = False,
    conf_dirs: Sequence[Path] | None = None,
) -> list[dict]:
    """Run the grid of ``config``; ``compose(overrides)`` returns a run's config;
    ``conf_dirs`` are the config dirs (shipped and the user's) the presets and a
    ``tuned`` file's presets are checked in.

    Returns the rows written to ``comparison.csv``, in the grid's order (with
    ``config.resume``, the rows found too). Raises ValueError naming the setting before
    any run; Ctrl-C and SIGTERM (as KeyboardInterrupt) after writing what finished.
    """
    tuned = add_tuned(config, conf_dirs)
    _check(config)
    _check_presets(config, conf_dirs, compose, config.tuned)
    cells = list(_cells(config))
    keys = [_key(c[0], c[2], c[3], c[4], c[6]) for c in cells]
    out = Path(out_dir)
    digest = grid_digest(config)
    start = time.perf_counter()
    with claimed(out, what="compare"), terminate_as_interrupt():
        done = _prepare(out, digest, len(cells), config.resume)
        if done and not quiet:
            print(f"resuming: {len(done)} of {len(cells)} cells done", file=sys.stderr)
        try:
            for i, (fname, family, case, plant, sensor, kind, preset) in enumerate(cells):
                if keys[i] in done:
                    continue
                row = _run_cell(config, fname, family, case, plant, sensor, kind, preset, compose)
                done[keys[i]] = row
                _append(out / ROWS_FILE, {"cell": keys[i], "row": row})
                _write_csv([done[k] for k in keys if k in done], out / "comparison.csv")
                if not quiet:
                    shown = (
                        f"{_value(row, family.unit)} {family.unit}" if row["status"] == "ok" else ""
                    )
                    print(
                        f"[{i + 1}/{len(cells)}] {fname} {case.name} {plant} {sensor} "
                        f"{preset.preset}: {row['status']} {shown}",
                        file=sys.stderr,
                        flush=True,
                    )
        except KeyboardInterrupt:
            rows = [done[k] for k in keys if k in done]
            _finish(rows, config, tuned, out)
            if not quiet:
                print(
                    f"interrupted: {len(rows)} of {len(cells)} cells finished, kept in "
                    f"{out / 'comparison.csv'}; resume=true with the same grid runs the rest",
                    file=sys.stderr,
                )
            raise
        rows = [done[k] for k in keys]
        _finish(rows, config, tuned, out)
    if not quiet:
        print(f"{len(rows)} runs in {time.perf_counter() - start:.1f} s -> {out.resolve()}")
    return rows


def _run_cell(config, fname, family, case, plant, sensor, kind, preset, compose) -> dict:
    """One cell's row (an error row for a setting it cannot take, or a failing run)."""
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
        if result.error is not None and not isinstance(result.error, Exception):
            raise result.error  # Ctrl-C, SIGTERM: stop the comparison
        metrics = compute_metrics(
            result,
            t_start=setup.config.metrics.t_start,
            sim_time_s=setup.config.sim.duration,
            **setup.config.metrics.verdict(),
        )
        _factor(metrics, family.unit)  # a family is shown in a unit of its plants'
        row.update({k: metrics.get(k) for k in COLUMNS if k in metrics and k != "controller"})
        row["message"] = "" if result.error is None else repr(result.error)
    except ValueError as exc:  # a setting this controller cannot take here
        row.update(status="error", message=_first_line(exc))
    except Exception as exc:  # a run that failed: its row says so, the others run
        row.update(status="error", message=f"{type(exc).__name__}: {_first_line(exc)}")
    return row


def _finish(rows: list[dict], config: CompareConfig, tuned, out: Path) -> None:
    """The CSV, the tables and the figure of ``rows`` (each atomically)."""
    _write_csv(rows, out / "comparison.csv")
    write_text(out / "comparison.md", _markdown(rows, config, tuned))
    draw_figure(rows, out / "comparison.png", {n: f.unit for n, f in config.families.items()})


def not_ok(rows: list[dict]) -> list[dict]:
    """The rows that did not end ok."""
    return [r for r in rows if r.get("status") != "ok"]


def _write_csv(rows: list[dict], path: Path) -> None:
    with atomic_write(path) as tmp, tmp.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: row.get(k, "") for k in COLUMNS})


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
