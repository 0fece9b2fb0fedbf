"""Every controller tuned with the same budget: the comparison's equal-budget rows.

A hand-set preset is one engineer's afternoon; a table of presets compares afternoons as
much as methods. :func:`run_budget` gives every controller kind of a plant family the
same search instead: for each family of ``conf/compare.yaml`` and each tune preset of
``budget.tune[family]`` (``conf/tune/<name>.yaml``: the experiment, the controller
preset, the plants and seeds, the search space), it runs

    rhonn-tune -m tune=<name> hydra.sweeper.n_trials=<budget.n_trials>
        sensor=<budget.sensor> hydra.sweep.dir=<out>/<name>

in a subprocess (Hydra's Optuna sweeper, TPE seeded: the same trials for the same
budget), one after another, and reads the best setting from
``<out>/<name>/optimization_results.yaml``. Every tuning has the same number of trials,
the same sensor and the same objective (the mean RMS tracking error over the family's
plants, ``tune.objective``); the search spaces of a family give the settings that mean
the same (the tracking-error poles, the observer's) the same ranges, and a controller
with more design settings (the RHONN's adaptation gain) searches more of them with the
same trials.

It writes ``<out>/tuned.yaml``::

    n_trials: 30
    sensor: encoder
    families:
      arm:
      - {kind: pid, preset: pid, tune: arm_pid, experiment: paper_sim1_disturbed,
         objective: 0.00071, overrides: [controller.bandwidth=..., ...]}

which ``python experiments/compare.py tuned=<out>/tuned.yaml`` adds to the grid: one
row per entry, labelled ``<kind> (tuned: N trials)``, plus an equal-budget table. A
tuning that fails stops the run with its tune preset named, and so does one whose best
trial scored ``tune.penalty`` for any run (a penalty is never written as a tuned
setting); ``tuned.yaml`` is written once every tuning is done (atomically: a Ctrl-C
leaves none).
"""

from __future__ import annotations

import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from omegaconf import OmegaConf

from rhonn_mj.files import tool_outputs, write_text
from rhonn_mj.resources import conf_dir

__all__ = ["run_budget", "tune_preset_choices", "preset_kind", "load_tuned"]

#: The keys of a tuned.yaml, and of each of its entries (anything else is a typo).
TUNED_KEYS = ("n_trials", "sensor", "families")
ENTRY_KEYS = ("kind", "preset", "tune", "experiment", "objective", "overrides")


def _dirs(conf_dirs: Path | Sequence[Path] | None) -> list[Path]:
    """The config dirs to read presets from: the shipped one if None."""
    if conf_dirs is None:
        return [conf_dir()]
    return [Path(conf_dirs)] if isinstance(conf_dirs, str | Path) else [Path(d) for d in conf_dirs]


def _preset_file(conf_dirs, group: str, name: str) -> Path | None:
    """``DIR/group/name.yaml`` of the first of ``conf_dirs`` that has it (Hydra's order:
    the shipped dir, then the user's)."""
    for d in _dirs(conf_dirs):
        if (d / group / f"{name}.yaml").is_file():
            return d / group / f"{name}.yaml"
    return None


def _presets(conf_dirs, group: str) -> list[str]:
    return sorted({p.stem for d in _dirs(conf_dirs) for p in (d / group).glob("*.yaml")})


def tune_preset_choices(
    name: str, conf_dirs: Path | Sequence[Path] | None = None
) -> dict[str, str]:
    """The groups a tune preset chooses (``override /controller: pid`` ->
    ``{"controller": "pid"}``), read from ``conf/tune/<name>.yaml``'s defaults list
    (``conf_dirs``: the shipped config dir and the user's, in Hydra's order)."""
    path = _preset_file(conf_dirs, "tune", name)
    if path is None:
        known = _presets(conf_dirs, "tune")
        raise ValueError(f"budget.tune: no tune preset {name!r} (conf/tune/ has {known})")
    choices = {}
    for entry in OmegaConf.load(path).get("defaults", []):
        if isinstance(entry, str):
            continue
        for key, value in entry.items():
            choices[str(key).removeprefix("override ").lstrip("/")] = str(value)
    for group in ("experiment", "controller"):
        if group not in choices:
            raise ValueError(f"conf/tune/{name}.yaml must choose an {group} (override /{group})")
    return choices


def preset_kind(preset: str, conf_dirs: Path | Sequence[Path] | None = None) -> str:
    """The controller kind of ``conf/controller/<preset>.yaml``: its ``kind``, else the
    kind of the schema or preset it derives from (its defaults list, followed)."""
    seen = []
    while preset not in seen:
        seen.append(preset)
        path = _preset_file(conf_dirs, "controller", preset)
        if path is None:
            raise ValueError(f"no controller preset {preset!r} (conf/controller/)")
        cfg = OmegaConf.load(path)
        if "kind" in cfg:
            return str(cfg.kind)
        parents = [d for d in cfg.get("defaults", []) if isinstance(d, str) and d != "_self_"]
        if not parents:
            break
        if parents[0].endswith("_schema"):
            return parents[0].removesuffix("_schema")
        preset = parents[0]
    raise ValueError(f"controller preset {seen[0]!r}: no kind (no schema in its defaults)")


def run_budget(
    budget,
    families,
    *,
    out_dir: str | Path,
    overrides: list[str] = (),
    quiet: bool = False,
    conf_dirs: Sequence[Path] | None = None,
) -> dict:
    """Tune every preset of ``budget.tune`` with ``budget.n_trials`` trials (module
    docstring); return the content written to ``<out_dir>/tuned.yaml``. ``conf_dirs``:
    where the tune and controller presets are read (default: the shipped config dir);
    ``overrides`` go to every tuning (the user's ``hydra.searchpath`` among them)."""
    from rhonn_mj.control.registry import controller_class

    if budget.n_trials < 1:
        raise ValueError(f"budget.n_trials must be an integer >= 1, got {budget.n_trials}")
    if not budget.tune:
        raise ValueError("budget.tune is empty: name tune presets per family (conf/compare.yaml)")
    sensors = _presets(conf_dirs, "sensor")
    if budget.sensor not in sensors:
        raise ValueError(f"budget.sensor must be one of {sensors}, got {budget.sensor!r}")
    plan = []
    for family, presets in budget.tune.items():
        if family not in families:
            raise ValueError(
                f"budget.tune.{family}: no such family in compare.families ({sorted(families)})"
            )
        for name in presets:
            choices = tune_preset_choices(name, conf_dirs)
            kind = preset_kind(choices["controller"], conf_dirs)
            controller_class(kind)  # an unknown kind lists the known ones
            plan.append((family, name, kind, choices))
    out = Path(out_dir)
    found = tool_outputs(out)
    if found:
        raise ValueError(
            f"the output directory {str(out)!r} already holds results ({', '.join(found)}); "
            "choose another hydra.run.dir"
        )
    out.mkdir(parents=True, exist_ok=True)
    tuned: dict = {"n_trials": int(budget.n_trials), "sensor": budget.sensor, "families": {}}
    start = time.perf_counter()
    for k, (family, name, kind, choices) in enumerate(plan):
        sweep = out / name
        cmd = [
            sys.executable,
            "-m",
            "rhonn_mj.cli.tune",
            "-m",
            f"tune={name}",
            f"hydra.sweeper.n_trials={budget.n_trials}",
            f"sensor={budget.sensor}",
            f"hydra.sweep.dir={sweep}",
            *overrides,
        ]
        if not quiet:
            print(f"[{k + 1}/{len(plan)}] tuning {name} ({budget.n_trials} trials)", flush=True)
        proc = subprocess.run(cmd, capture_output=True, text=True)
        results = sweep / "optimization_results.yaml"
        if proc.returncode != 0 or not results.is_file():
            tail = (proc.stderr or proc.stdout).strip().splitlines()[-3:]
            raise RuntimeError(
                f"tuning {name} failed (exit status {proc.returncode}): " + " | ".join(tail)
            )
        best = OmegaConf.to_container(OmegaConf.load(results))
        _refuse_a_penalty(name, kind, choices["controller"], sweep, float(best["best_value"]))
        entry = {
            "kind": kind,
            "preset": choices["controller"],
            "tune": name,
            "experiment": choices["experiment"],
            "objective": float(best["best_value"]),
            "overrides": [f"{key}={value}" for key, value in best["best_params"].items()],
        }
        tuned["families"].setdefault(family, []).append(entry)
        if not quiet:
            print(f"    best {entry['objective']:.4g}: {' '.join(entry['overrides'])}", flush=True)
    header = (
        "# Written by experiments/equal_budget.py: every controller tuned with the same\n"
        f"# budget ({budget.n_trials} Optuna trials, sensor {budget.sensor}; objective: mean\n"
        "# RMS tracking error [rad] over the family's plants). Use with\n"
        "#   python experiments/compare.py tuned=<this file>\n"
    )
    write_text(out / "tuned.yaml", header + OmegaConf.to_yaml(OmegaConf.create(tuned)))
    if not quiet:
        print(f"{len(plan)} tunings in {time.perf_counter() - start:.0f} s -> {out / 'tuned.yaml'}")
    return tuned


def _refuse_a_penalty(name: str, kind: str, preset: str, sweep: Path, best: float) -> None:
    """Raise RuntimeError if the best trial of the tuning ``name`` in ``sweep`` has a run
    that did not end ok (its objective holds ``tune.penalty``): that is no tuned setting."""
    import json

    trials = []
    for path in sorted(sweep.glob("*/trial.json")):
        try:
            trials.append(json.loads(path.read_text()))
        except (OSError, ValueError):
            continue
    if not trials:
        raise RuntimeError(f"tuning {name} ({kind}, preset {preset}): no trial.json in {sweep}")
    top = min(trials, key=lambda t: t.get("objective", float("inf")))
    bad = [r for r in top.get("runs", []) if r.get("status") != "ok"]
    if bad or not top.get("runs"):
        statuses = ", ".join(sorted({str(r.get("status")) for r in bad}))
        raise RuntimeError(
            f"tuning {name} found nothing for controller {kind} (preset {preset}): its best "
            f"trial (objective {best:g}) scored tune.penalty for {len(bad)} of "
            f"{len(top.get('runs', []))} runs ({statuses}); no penalty is written to "
            "tuned.yaml"
        )


def load_tuned(path: str | Path, conf_dirs: Path | Sequence[Path] | None = None) -> dict:
    """A ``tuned.yaml`` of :func:`run_budget`, checked: ``n_trials`` an integer >= 1,
    ``sensor`` a name, ``families`` a mapping of lists of entries, each with a ``kind``,
    an existing controller ``preset`` of that kind, the ``experiment`` it was tuned on
    and ``overrides``, a list of ``key=value``; the errors start with ``tuned:``."""
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"tuned: no file {str(p)!r} (written by experiments/equal_budget.py)")
    data = OmegaConf.to_container(OmegaConf.load(p))
    what = f"tuned: {str(p)!r}"
    if not isinstance(data, dict):
        raise ValueError(f"{what} is not a tuned.yaml of experiments/equal_budget.py")
    unknown = sorted(set(data) - set(TUNED_KEYS))
    if unknown:
        raise ValueError(f"{what}: unknown key(s) {unknown}; known: {list(TUNED_KEYS)}")
    if not isinstance(data.get("families"), dict):
        raise ValueError(
            f"{what}: families must be a mapping of family: [entries], got {data.get('families')!r}"
        )
    n = data.get("n_trials")
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ValueError(f"{what}: n_trials must be an integer >= 1, got {n!r}")
    if not isinstance(data.get("sensor"), str):
        raise ValueError(f"{what}: sensor must be a sensor name, got {data.get('sensor')!r}")
    for family, entries in data["families"].items():
        if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
            raise ValueError(f"{what}: families.{family} must be a list of entries")
        for k, e in enumerate(entries):
            where = f"{what}: families.{family}[{k}]"
            unknown = sorted(set(e) - set(ENTRY_KEYS))
            if unknown:
                raise ValueError(f"{where}: unknown key(s) {unknown}; known: {list(ENTRY_KEYS)}")
            missing = {"kind", "preset", "overrides", "experiment"} - set(e)
            if missing:
                raise ValueError(f"{where} lacks {sorted(missing)}")
            overrides = e["overrides"]
            if not isinstance(overrides, list) or not all(
                isinstance(o, str) and "=" in o for o in overrides
            ):
                raise ValueError(
                    f"{where}.overrides must be a list of key=value, got {overrides!r}"
                )
            try:
                kind = preset_kind(str(e["preset"]), conf_dirs)
            except ValueError as exc:
                raise ValueError(f"{where}: {exc}") from None
            if kind != e["kind"]:
                raise ValueError(
                    f"{where}: preset {e['preset']!r} is of kind {kind!r}, not {e['kind']!r}"
                )
    return data
