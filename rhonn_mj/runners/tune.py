"""Tuning a controller with a fixed budget, and the Hydra plugins sweeps use.

``python experiments/tune.py -m tune=heli_adrc`` composes ``conf/tune.yaml``: the whole
run config of ``conf/config.yaml`` plus a ``tune`` node (:class:`TuneSettings`), with
Hydra's Optuna sweeper as its sweeper. A preset in ``conf/tune/`` chooses the experiment
and the controller preset, the plants and seeds every trial runs, and the search space
(``hydra.sweeper.params``, keys of the run config such as
``controller.observer_bandwidth``). Optuna proposes ``hydra.sweeper.n_trials`` settings
(the budget); each is one Hydra job, :func:`run_trial`:

- for every plant preset of ``tune.plants`` and every seed of ``tune.seeds``, the run
  config of ``experiments/run.py experiment=E controller=C plant=P seed=S <trial's
  settings>`` is composed, built (:func:`rhonn_mj.runners.experiment.build`) and
  simulated without the truth channel and without recording or files;
- each run's score is its RMS tracking error after ``metrics.t_start`` (the output's
  unit: rad on the shipped plants), also for a run that ended ok but tracked poorly
  (``tracking: poor``, kept in ``trial.json``: its RMS error orders it among the others;
  ``runs_poor`` counts them); a run that diverged, failed, or could not be built
  with the trial's values scores ``tune.penalty`` (1000, above any run that did not
  diverge: those stay within ``metrics.divergence_bound``, 10);
- the trial's objective is the ``mean`` or the ``max`` (``tune.objective``) of the
  scores; it is returned to Optuna and written, with every run's numbers, to
  ``trial.json`` in the job's directory. The sweeper writes the best setting to
  ``<sweep dir>/optimization_results.yaml``.

Bad input is named before any simulation, exit status 2 (:class:`TuneGuard`, the tune
config's Hydra callback): a search-space key that is not a setting of the run, a bound
of the wrong type or that the controller cannot be built with, a plant preset that does
not exist or the controller cannot run on, bad ``tune`` settings.

:func:`check_plugins` names the package to install when a launcher or sweeper plugin
asked for on the command line (``hydra/launcher=joblib``, ``slurm``, ...) is missing;
``experiments/run.py`` and ``experiments/tune.py`` call it before Hydra starts.
"""

from __future__ import annotations

import importlib.util
import json
import math
import os
import re
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, ListConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from rhonn_mj.files import write_text
from rhonn_mj.runners.exit_status import (
    EXIT_CODES,
    RunGuard,
    SettingError,
    guarded,
    report_setting_error,
)

__all__ = [
    "PLUGINS",
    "TRIAL_FILE",
    "TuneGuard",
    "TuneSettings",
    "check_plugins",
    "check_preset",
    "check_tune",
    "objective",
    "register_tune_configs",
    "require_plugins",
    "run_trial",
    "search_space",
    "penalty_only",
]

#: Hydra plugin configs by group and name -> (the plugin's module, the package to install).
#: ``slurm`` is ours (conf/hydra/launcher/slurm.yaml), on top of ``submitit_slurm``.
PLUGINS = {
    ("hydra/launcher", "joblib"): ("hydra_plugins.hydra_joblib_launcher", "hydra-joblib-launcher"),
    ("hydra/launcher", "submitit_local"): (
        "hydra_plugins.hydra_submitit_launcher",
        "hydra-submitit-launcher",
    ),
    ("hydra/launcher", "submitit_slurm"): (
        "hydra_plugins.hydra_submitit_launcher",
        "hydra-submitit-launcher",
    ),
    ("hydra/launcher", "slurm"): (
        "hydra_plugins.hydra_submitit_launcher",
        "hydra-submitit-launcher",
    ),
    ("hydra/sweeper", "optuna"): ("hydra_plugins.hydra_optuna_sweeper", "hydra-optuna-sweeper"),
}

#: The file a trial writes into its job directory.
TRIAL_FILE = "trial.json"

_OBJECTIVES = ("mean", "max")
_GROUP_OVERRIDE = re.compile(r"^(?:\+\+|\+|~)?(hydra/(?:launcher|sweeper))=(\S+)$")


# --------------------------------------------------------------------------- plugins


def _installed(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):  # the namespace package hydra_plugins is absent
        return False


def check_plugins(argv: Iterable[str], needed: Iterable[tuple[str, str]] = ()) -> None:
    """Raise :class:`SettingError` naming the package of a missing plugin.

    ``argv`` are the command-line arguments (``hydra/launcher=NAME``,
    ``hydra/sweeper=NAME`` are looked at); ``needed`` (group, name) pairs a config
    chooses by default (``conf/tune.yaml``: the Optuna sweeper) unless ``argv``
    chooses another for the group. Names not in :data:`PLUGINS` are left to Hydra.
    """
    chosen = dict(needed)
    for arg in argv:
        match = _GROUP_OVERRIDE.match(arg)
        if match:
            chosen[match.group(1)] = match.group(2)
    for group, name in chosen.items():
        plugin = PLUGINS.get((group, name))
        if plugin is None or _installed(plugin[0]):
            continue
        raise SettingError(
            f"{group}={name} needs the Hydra plugin {plugin[1]!r}, which is not installed: "
            f"pip install {plugin[1]} (or pip install -e '.[cluster]' in the project)"
        )


def require_plugins(
    argv: Sequence[str],
    needed: Iterable[tuple[str, str]] = (),
    *,
    presets: tuple[str | Path | Sequence[str | Path], str] | None = None,
) -> None:
    """:func:`check_plugins` (and :func:`check_preset` of ``presets = (conf_dirs, group)``),
    or the error's one line and exit status 2."""
    try:
        check_plugins(argv, needed)
        if presets is not None:
            check_preset(argv, *presets)
    except SettingError as exc:
        report_setting_error(exc)
        sys.exit(EXIT_CODES["setting"])


def check_preset(
    argv: Iterable[str], conf_dirs: str | Path | Sequence[str | Path], group: str = "tune"
) -> None:
    """Raise :class:`SettingError` listing the presets if ``group=NAME`` on the command
    line names no ``DIR/group/NAME.yaml`` in any of ``conf_dirs`` (the shipped config
    dir and the user's; Hydra's own error exits 1)."""
    dirs = [conf_dirs] if isinstance(conf_dirs, str | Path) else list(conf_dirs)
    presets = sorted({p.stem for d in dirs for p in (Path(d) / group).glob("*.yaml")})
    for arg in argv:
        name = arg.partition("=")[2] if arg.startswith(f"{group}=") else None
        if name is not None and name not in presets:
            raise SettingError(f"{group}: no preset {name!r}; known: {', '.join(presets)}")


# --------------------------------------------------------------------------- settings


@dataclass
class TuneSettings:
    """The ``tune`` node of ``conf/tune.yaml``.

    ``plants``: plant presets (``conf/plant/``) every trial runs, each with every seed of
    ``seeds``; ``objective``: ``mean`` or ``max`` of the runs' RMS tracking errors;
    ``penalty``: the score of a run that diverged, failed or could not be built with the
    trial's values (must exceed ``metrics.divergence_bound``).
    """

    plants: list[str] = field(default_factory=list)
    seeds: list[int] = field(default_factory=lambda: [0])
    objective: str = "mean"
    penalty: float = 1000.0


def register_tune_configs() -> None:
    """Store ``tune_schema`` (the typed ``tune`` node; idempotent). ``conf/tune.yaml``
    puts it before ``config``: the root stays the run's schema, with ``tune`` beside."""
    from hydra.core.config_store import ConfigStore

    from rhonn_mj.config import register_configs

    register_configs()
    ConfigStore.instance().store(name="tune_schema", node={"tune": TuneSettings})


def _settings(cfg: DictConfig) -> TuneSettings:
    node = cfg.get("tune")
    if node is None:
        raise SettingError("tune: no tune settings (compose conf/tune.yaml)")
    merged = OmegaConf.merge(OmegaConf.structured(TuneSettings), node)
    settings: TuneSettings = OmegaConf.to_object(merged)  # type: ignore[assignment]
    if not settings.plants:
        raise SettingError("tune.plants is empty: name the plant presets every trial runs")
    if not settings.seeds or any(s < 0 for s in settings.seeds):
        raise SettingError(
            f"tune.seeds must be a non-empty list of seeds >= 0, got {settings.seeds}"
        )
    if settings.objective not in _OBJECTIVES:
        raise SettingError(
            f"tune.objective must be one of {', '.join(_OBJECTIVES)}, got {settings.objective!r}"
        )
    bound = float(cfg.metrics.divergence_bound)
    if not (math.isfinite(settings.penalty) and settings.penalty > bound):
        raise SettingError(
            f"tune.penalty must be finite and above metrics.divergence_bound ({bound:g}), so "
            f"a diverged run scores worse than any other; got {settings.penalty}"
        )
    return settings


# --------------------------------------------------------------------------- search space


def _parse(overrides: Iterable[str]):
    from hydra.core.override_parser.overrides_parser import OverridesParser

    return OverridesParser.create().parse_overrides(list(overrides))


def _values(override) -> list[str]:
    """Values that stand for a (sweep) override: an interval's bounds, a choice's or a
    range's elements (first and last), or the value."""
    if not override.is_sweep_override():
        return [override.get_value_element_as_str()]
    if override.is_interval_sweep():
        value = override.value()
        return [repr(value.start), repr(value.end)]
    values = list(override.sweep_string_iterator())
    return values if len(values) <= 2 else [values[0], values[-1]]


def search_space(hydra_node: Any) -> dict[str, list[str]]:
    """The search space of the sweep: ``hydra.sweeper.params`` and the sweep overrides of
    the command line (``hydra_node`` is the ``hydra`` node of the composed config, or
    ``HydraConfig.get()``), each key with the values that stand for it (:func:`_values`)."""
    lines = []
    params = OmegaConf.select(hydra_node, "sweeper.params", default=None)
    if params:
        lines += [f"{key}={value}" for key, value in params.items()]
    task = OmegaConf.select(hydra_node, "overrides.task", default=None) or []
    lines += [line for line in task if any(o.is_sweep_override() for o in _parse([line]))]
    return {o.get_key_element(): _values(o) for o in _parse(lines)}


def _plain(overrides: Iterable[str], drop: Iterable[str] = ()) -> list[str]:
    """``overrides`` with each sweep replaced by its first value and the keys ``drop``
    removed."""
    overrides, out, drop = list(overrides), [], set(drop)
    for line, override in zip(overrides, _parse(overrides), strict=True):
        if override.key_or_group in drop:
            continue
        if override.is_sweep_override():
            line = f"{override.get_key_element()}={_values(override)[0]}"
        out.append(line)
    return out


def _run_config(cfg: DictConfig, seed: int | None = None) -> DictConfig:
    """The run config of a composed tune config: without ``tune`` and ``hydra``."""
    run = OmegaConf.masked_copy(cfg, [k for k in cfg.keys() if k not in ("tune", "hydra")])
    if seed is not None:
        run.seed = seed
    return run


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    key = getattr(exc, "full_key", None)
    head = text[0] if text else type(exc).__name__
    return f"{key}: {head}" if key and key not in head else head


def _compose_error(what: str, exc: BaseException) -> SettingError:
    """One line from Hydra's composition error (its options listed, its search path not)."""
    cause = exc.__cause__ if exc.__cause__ is not None else exc
    lines = []
    for line in str(exc).strip().splitlines():
        if line.startswith("Config search path"):
            break
        if line.strip():
            lines.append(line.strip())
    text = type(exc).__name__
    if lines:
        text = lines[0] + (" " + lines[1] + " " + ", ".join(lines[2:]) if len(lines) > 1 else "")
    if cause is not exc:
        text += f" ({_first_line(cause)})"
    return SettingError(f"{what}: {text}")


def _known_keys(cfg: DictConfig, key: str) -> str:
    parent = key.rpartition(".")[0]
    node = OmegaConf.select(cfg, parent) if parent else cfg
    if isinstance(node, DictConfig):
        return f"; the settings of {parent or 'the run'} are: {', '.join(map(str, node.keys()))}"
    return ""


def check_tune(
    cfg: DictConfig,
    compose: Callable[[list[str]], DictConfig],
    *,
    overrides: Sequence[str] = (),
    space: dict[str, list[str]] | None = None,
) -> TuneSettings:
    """Name any bad input of a tuning sweep before its first simulation.

    ``cfg`` is the composed tune config (with its ``hydra`` node when ``space`` is None),
    ``compose(overrides)`` composes it again, ``overrides`` are the sweep's task
    overrides. Checks the ``tune`` settings; that every search-space key is a value of the
    run config, and that the run config composes and the controller builds at each
    bound; that every plant preset composes and builds. Raises :class:`SettingError`.
    """
    from rhonn_mj.runners.experiment import build

    settings = _settings(cfg)
    space = search_space(cfg.hydra) if space is None else space
    base = _plain(overrides, drop=("plant", "seed"))
    missing = object()
    for key in space:
        if key == "tune" or key.startswith(("tune.", "hydra.", "hydra/")):
            raise SettingError(f"hydra.sweeper.params: {key} is not a setting of the run")
        if OmegaConf.select(cfg, key, default=missing) is missing:
            raise SettingError(
                f"hydra.sweeper.params: {key} is not a setting of the run "
                f"(controller kind {cfg.controller.kind!r}){_known_keys(cfg, key)}"
            )
    others = _plain(base, drop=space)  # each key at each of its values, the others as preset
    for key, values in space.items():
        for value in values:
            line = f"{key}={value}"
            try:
                trial = compose([*others, line, f"plant={settings.plants[0]}"])
                build(_run_config(trial, settings.seeds[0]))
            except SettingError:
                raise
            except (ValueError, TypeError, OmegaConfBaseException) as exc:
                raise SettingError(f"hydra.sweeper.params: {line}: {_first_line(exc)}") from exc
            except Exception as exc:  # Hydra's ConfigCompositionException
                raise _compose_error(f"hydra.sweeper.params: {line}", exc) from exc
    for plant in settings.plants:
        try:
            run = compose([*base, f"plant={plant}"])
        except Exception as exc:  # Hydra's ConfigCompositionException: no such preset
            raise _compose_error(f"tune.plants: plant={plant}", exc) from exc
        try:
            build(_run_config(run, settings.seeds[0]))
        except (ValueError, TypeError, OmegaConfBaseException) as exc:
            raise SettingError(f"tune.plants: plant={plant}: {_first_line(exc)}") from exc
    return settings


# --------------------------------------------------------------------------- one trial


def objective(scores: Sequence[float], kind: str) -> float:
    """The mean or the max of ``scores``."""
    if kind == "max":
        return float(max(scores))
    return float(sum(scores) / len(scores))


def _score(run: dict, penalty: float) -> float:
    rms = run.get("rms_tracking_error")
    if run["status"] != "ok" or rms is None or not math.isfinite(rms):
        return penalty
    return float(rms)


def _finite(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def run_trial(
    cfg: DictConfig,
    compose: Callable[[list[str]], DictConfig],
    *,
    overrides: Sequence[str] = (),
    out_dir: str | Path | None = ".",
    space_keys: Iterable[str] = (),
    quiet: bool = False,
) -> tuple[float, dict]:
    """One trial: every plant x seed of ``cfg.tune`` at the trial's settings.

    ``compose(overrides)`` composes the tune config; ``overrides`` are the job's task
    overrides (the trial's settings among them); the run of plant ``P`` is composed from
    them plus ``plant=P``. Returns the objective and the summary written to
    ``out_dir/trial.json`` (none if ``out_dir`` is None). A run that cannot be built with
    the trial's values, diverges or fails scores ``tune.penalty``; Ctrl-C stops the trial.
    """
    from rhonn_mj.runners.experiment import build
    from rhonn_mj.sim.metrics import compute_metrics

    settings = _settings(cfg)
    base = _plain(overrides, drop=("plant", "seed"))
    start = time.perf_counter()
    runs = []
    for plant in settings.plants:
        composed = None
        try:
            composed = compose([*base, f"plant={plant}"])
        except Exception as exc:  # checked before the sweep; a trial's bad value
            message = _compose_error(f"plant={plant}", exc)
        for seed in settings.seeds:
            run: dict[str, Any] = dict(plant=plant, seed=seed)
            if composed is None:
                run.update(status="setting", message=str(message))
                runs.append(run)
                continue
            try:
                setup = build(_run_config(composed, seed))
            except (ValueError, TypeError, OmegaConfBaseException) as exc:
                run.update(status="setting", message=_first_line(exc))
                runs.append(run)
                continue
            result = setup.simulate(truth=False)
            if result.error is not None and not isinstance(result.error, Exception):
                raise result.error  # Ctrl-C, SIGTERM: stop the trial (and the sweep)
            metrics = compute_metrics(
                result,
                t_start=setup.config.metrics.t_start,
                sim_time_s=setup.config.sim.duration,
                **setup.config.metrics.verdict(),
            )
            run.update(
                status=metrics["status"],
                tracking=metrics["tracking"],
                unit=metrics["unit"],
                rms_tracking_error=_finite(metrics["rms_tracking_error"]),
                max_tracking_error=_finite(metrics["max_tracking_error"]),
                saturation_fraction=_finite(metrics.get("saturation_fraction")),
                diverged_at=metrics["diverged_at"],
                message="" if result.error is None else repr(result.error),
            )
            runs.append(run)
    scores = [_score(run, settings.penalty) for run in runs]
    for run, score in zip(runs, scores, strict=True):
        run["score"] = score
    value = objective(scores, settings.objective)
    params = {}
    for key in space_keys:
        found = OmegaConf.select(cfg, key, default=None)
        params[key] = (
            OmegaConf.to_container(found) if isinstance(found, DictConfig | ListConfig) else found
        )
    summary = dict(
        objective=value,
        objective_kind=f"{settings.objective} of the runs' rms_tracking_error "
        f"(t >= metrics.t_start; tune.penalty = {settings.penalty:g} for a run that did "
        "not end ok)",
        params=params,
        overrides=list(overrides),
        runs_not_ok=sum(run["status"] != "ok" for run in runs),
        runs_poor=sum(run.get("tracking") == "poor" for run in runs),
        runs=runs,
        wall_s=time.perf_counter() - start,
    )
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        write_text(out / TRIAL_FILE, json.dumps(summary, indent=2, allow_nan=False) + "\n")
    if not quiet:
        shown = " ".join(
            f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}" for k, v in params.items()
        )
        print(
            f"trial: objective {value:.6g} ({settings.objective} of {len(runs)} runs, "
            f"{summary['runs_not_ok']} not ok) {shown}",
            file=sys.stderr,
            flush=True,
        )
    return value, summary


def penalty_only(trials: Sequence[dict]) -> tuple[str, int] | None:
    """If no run of any of ``trials`` (their trial.json) ended ok, so that every
    objective is the penalty: ``(what happened, exit code)``; else None."""
    runs = [run for trial in trials for run in trial.get("runs", [])]
    if not trials or not runs or any(run.get("status") == "ok" for run in runs):
        return None
    counts: dict[str, int] = {}
    for run in runs:
        counts[str(run.get("status"))] = counts.get(str(run.get("status")), 0) + 1
    first = next((run.get("message") for run in runs if run.get("message")), "")
    what = (
        f"no run of the {len(trials)} trial(s) ended ok, every objective is tune.penalty ("
        + ", ".join(f"{n} {status}" for status, n in sorted(counts.items()))
        + f" of {len(runs)} runs)"
        + (f"; first message: {first}" if first else "")
    )
    return what, max(EXIT_CODES.get(status, EXIT_CODES["error"]) for status in counts)


def _trials(jobs: Iterable[str]) -> list[dict]:
    out = []
    for job in jobs:
        try:
            out.append(json.loads((Path(job) / TRIAL_FILE).read_text()))
        except (OSError, ValueError):
            continue
    return out


# --------------------------------------------------------------------------- callback


def _refuse_or_clear_tuning(directory: Path, overwrite: bool) -> None:
    """A directory that holds a tuning result (optimization_results.yaml, trial.json)."""
    found = [
        p for p in (directory / "optimization_results.yaml", directory / TRIAL_FILE) if p.exists()
    ]
    if directory.is_dir():
        found += sorted(directory.glob(f"*/{TRIAL_FILE}"))
    if not found:
        return
    if not overwrite:
        report_setting_error(
            SettingError(
                f"the output directory {str(directory)!r} already holds a tuning result "
                f"({', '.join(str(p.relative_to(directory)) for p in found[:3])}"
                f"{', ...' if len(found) > 3 else ''}); choose another hydra.sweep.dir / "
                "hydra.run.dir, or pass overwrite=true to replace it"
            )
        )
        sys.exit(EXIT_CODES["setting"])
    for p in found:
        p.unlink()
        print(f"removed {p}", file=sys.stderr)


class TuneGuard(RunGuard):
    """:class:`RunGuard` for ``conf/tune.yaml``: also refuses a directory holding a tuning
    result, and checks the search space, the plants and the ``tune`` settings
    (:func:`check_tune`) before the first trial; a bad one is exit status 2."""

    def _check(self, config: DictConfig, config_name: str | None, space) -> None:
        from rhonn_mj.runners.search_path import compose_app

        task = list(OmegaConf.select(config, "hydra.overrides.task", default=None) or [])
        try:
            check_tune(
                config,
                lambda overrides: compose_app(config_name or "tune", overrides, config.hydra),
                overrides=task,
                space=space,
            )
        except SettingError as exc:
            if os.environ.get("HYDRA_FULL_ERROR", "") == "1":
                raise
            report_setting_error(exc)
            sys.exit(EXIT_CODES["setting"])

    @guarded
    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        super().on_run_start(config, **kwargs)
        _refuse_or_clear_tuning(Path(config.hydra.run.dir), bool(config.get("overwrite", False)))
        self._check(config, kwargs.get("config_name"), space={})

    @guarded
    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        super().on_multirun_start(config, **kwargs)
        _refuse_or_clear_tuning(Path(config.hydra.sweep.dir), bool(config.get("overwrite", False)))
        self._check(config, kwargs.get("config_name"), space=None)

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        """After the sweep's own report: a tuning none of whose runs ended ok (every
        trial scored the penalty) found nothing, and exits with the worst run's code."""
        jobs = list(self._sweep_jobs(Path(config.hydra.sweep.dir)))
        super().on_multirun_end(config, **kwargs)
        found = penalty_only(_trials(jobs))
        if found is not None:
            print(f"error: the tuning found no setting: {found[0]}", file=sys.stderr)
            sys.exit(found[1])
