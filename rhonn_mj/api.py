"""The suite from Python: compose a config, build it, simulate, evaluate; a controller alone.

Usage::

    import rhonn_mj

    cfg = rhonn_mj.compose(["experiment=paper_sim1", "sim.duration=2"])
    result, metrics = rhonn_mj.evaluate(cfg)           # build + simulate + metrics
    print(metrics["rms_tracking_error"], result.u.shape)

    setup = rhonn_mj.build(cfg)                        # the parts, to look at or reuse
    result = setup.simulate(compiled=False)            # the Python reference loop

    controller = rhonn_mj.make_controller(cfg)         # in a loop of your own
    controller.reset()
    u = controller.step(t, y, reference_row)[0]        # reference_row: [y_d, ..., y_d^(rho)]

:func:`compose` is Hydra's compose of the shipped ``conf/config.yaml`` (the same config
``experiments/run.py`` composes from its command line) with a list of overrides, a
directory of the user's own configs added to Hydra's search path; it returns the typed
:class:`~rhonn_mj.config.Config`, validated, and leaves Hydra's global state as it found
it (so it works inside a ``@hydra.main`` application too). Every function here that
takes a config takes either that, a composed ``DictConfig``, or a list of overrides
(composed for you). A bad setting raises :class:`~rhonn_mj.runners.exit_status.SettingError`
(a ``ValueError``) with one line naming it, before any simulation step.

docs/python_api.md is the user's page; ``examples/python_api.py`` its runnable example.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from omegaconf import DictConfig

    from rhonn_mj.config import Config
    from rhonn_mj.runners.experiment import Setup
    from rhonn_mj.sim.protocols import Controller
    from rhonn_mj.sim.result import Result

__all__ = ["compose", "as_setup", "build", "simulate", "evaluate", "make_controller"]


def shipped_conf_dir() -> Path:
    """The directory of the suite's own configs (``conf/``; the one place the API finds it)."""
    from rhonn_mj.resources import conf_dir

    return conf_dir()


def _composition_message(exc: BaseException) -> str:
    """One line for a config Hydra could not compose: the setting, what was wrong."""
    from hydra.errors import MissingConfigException

    from rhonn_mj.runners.exit_status import _setting_named

    lines = [line.strip() for line in str(exc).strip().splitlines() if line.strip()]
    text = lines[0] if lines else type(exc).__name__
    if isinstance(exc, MissingConfigException):
        # Hydra lists the group's options one per line after "Available options in ..."
        raw = str(exc).splitlines()
        start = next((i for i, line in enumerate(raw) if line.startswith("Available")), None)
        if start is not None:
            options = []
            for line in raw[start + 1 :]:
                if not line.startswith("\t"):
                    break
                if not line.strip().endswith("_schema"):
                    options.append(line.strip())
            text += f"; available: {', '.join(options)}"
    cause = exc.__cause__
    if cause is not None and str(cause).strip():
        text += f" ({str(cause).strip().splitlines()[0]})"
    return f"bad setting {_setting_named(exc)}: {text}"


def _compose_node(
    overrides: Sequence[str], *, config_dir: str | Path | None, config_name: str
) -> DictConfig:
    """Hydra's compose of ``config_name`` with ``overrides``; GlobalHydra as it was."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from hydra.errors import ConfigCompositionException, OverrideParseException

    from rhonn_mj.config import register_configs
    from rhonn_mj.runners.exit_status import SettingError

    if isinstance(overrides, str):
        overrides = [overrides]
    overrides = list(overrides)
    for item in overrides:
        if not isinstance(item, str):
            raise SettingError(
                f"overrides must be strings like 'sim.duration=2', got {item!r} "
                f"({type(item).__name__})"
            )
    if config_dir is not None:
        path = Path(config_dir).expanduser().resolve()
        if not path.is_dir():
            raise SettingError(f"config_dir: no such directory {str(config_dir)!r}")
        if any(o.lstrip("+~").startswith("hydra.searchpath") for o in overrides):
            raise SettingError("pass a config_dir or a hydra.searchpath override, not both")
        quote = "'" if "'" not in str(path) else '"'  # a quoted string: spaces, commas
        overrides.append(f"hydra.searchpath=[{quote}file://{path}{quote}]")
    register_configs()
    hydra = GlobalHydra.instance()
    outer = hydra.hydra  # an application's Hydra (inside @hydra.main): put back after
    hydra.clear()
    try:
        with initialize_config_dir(config_dir=str(shipped_conf_dir()), version_base=None):
            return hydra_compose(config_name, overrides=overrides)
    except (ConfigCompositionException, OverrideParseException) as exc:
        raise SettingError(_composition_message(exc)) from exc
    finally:
        GlobalHydra.instance().hydra = outer


def compose(
    overrides: Sequence[str] = (),
    *,
    config_dir: str | Path | None = None,
) -> Config:
    """The typed config of one run: ``conf/config.yaml`` with ``overrides``.

    Parameters
    ----------
    overrides : Hydra overrides, as on the command line of ``experiments/run.py``:
        ``["experiment=heli_course", "sensor=encoder", "sim.duration=2"]`` (one string
        is taken as one override).
    config_dir : a directory of the user's own configs (the suite's layout: ``controller/``,
        ``experiment/``, ...), added to Hydra's search path after the suite's ``conf/``
        (Hydra's ``--config-dir`` does the same); its presets are chosen by name like
        the shipped ones.

    Returns
    -------
    Config, validated against the schema (the controller's settings in its kind's schema).

    Raises
    ------
    SettingError
        (a ``ValueError``) one line naming the setting: an override of a key that does
        not exist, an option of a config group that does not exist (listing those
        there are), a value of the wrong type, a ``config_dir`` that does not exist.
    """
    from omegaconf.errors import OmegaConfBaseException

    from rhonn_mj.runners.exit_status import SettingError
    from rhonn_mj.runners.experiment import _setting_message, as_config

    node = _compose_node(overrides, config_dir=config_dir, config_name="config")
    try:
        return as_config(node)
    except (ValueError, TypeError, OmegaConfBaseException) as exc:
        raise SettingError(_setting_message(exc)) from exc


def _config(config: Config | DictConfig | Sequence[str]) -> Config | DictConfig:
    """``config`` itself, or the config composed from it if it is a list of overrides."""
    if isinstance(config, str) or (isinstance(config, Sequence) and not hasattr(config, "keys")):
        return compose(config)
    return config


def as_setup(what: Setup | Config | DictConfig | Sequence[str]) -> Setup:
    """A :class:`~rhonn_mj.runners.experiment.Setup`: ``what`` itself, or built from it."""
    from rhonn_mj.runners.experiment import Setup

    return what if isinstance(what, Setup) else build(what)


def build(config: Config | DictConfig | Sequence[str]) -> Setup:
    """Build and validate the plant, controller, reference and disturbance of a run.

    ``config``: a :class:`~rhonn_mj.config.Config` (from :func:`compose`), a composed
    ``DictConfig``, or a list of overrides. Returns the
    :class:`~rhonn_mj.runners.experiment.Setup`: ``plant``, ``controller``,
    ``reference`` (N, rho + 1), ``disturbance`` (N,), ``config``, and
    :meth:`~rhonn_mj.runners.experiment.Setup.simulate`. Raises ``SettingError``
    naming a bad setting, before any step.
    """
    from omegaconf.errors import OmegaConfBaseException

    from rhonn_mj.runners.exit_status import SettingError
    from rhonn_mj.runners.experiment import _setting_message
    from rhonn_mj.runners.experiment import build as build_setup

    config = _config(config)
    try:
        return build_setup(config)
    except SettingError:
        raise
    except (ValueError, TypeError, OmegaConfBaseException) as exc:
        raise SettingError(_setting_message(exc)) from exc


def simulate(
    what: Setup | Config | DictConfig | Sequence[str],
    *,
    compiled: bool | None = None,
    truth: bool = True,
) -> Result:
    """Run one experiment and return its :class:`~rhonn_mj.sim.result.Result`.

    ``what``: a Setup (from :func:`build`; run again from its reset state), a config or
    a list of overrides. ``compiled``: None runs the compiled loop when the plant and the
    controller have one (the same numbers as the Python loop, tested), False the Python
    reference loop, True requires the compiled loop. ``truth``: also evaluate the
    plant's true f and g along the trajectory. Nothing is written to disk.

    A run that diverged or failed returns what it recorded (``result.status``
    ``"diverged"``, ``"error"``; ``result.error`` holds the exception of a failed run).
    """
    return as_setup(what).simulate(compiled=compiled, truth=truth)


def evaluate(
    what: Setup | Config | DictConfig | Sequence[str],
    *,
    compiled: bool | None = None,
) -> tuple[Result, dict[str, Any]]:
    """Simulate and score: ``(result, metrics)``.

    ``metrics`` are those ``experiments/run.py`` writes to ``metrics.json``
    (:func:`rhonn_mj.sim.metrics.compute_metrics`: ``status``, ``rms_tracking_error``,
    ``max_tracking_error`` after ``metrics.t_start``, ``max_abs_u``, ...).
    """
    from rhonn_mj.sim.metrics import compute_metrics

    setup = as_setup(what)
    result = setup.simulate(compiled=compiled)
    dt = setup.config.sim.control_period
    metrics = compute_metrics(
        result,
        t_start=setup.config.metrics.t_start,
        sim_time_s=float(result.time[-1] + dt) if result.time.size else 0.0,
    )
    return result, metrics


def make_controller(
    config: Any,
    *,
    relative_degree: int | None = None,
    dt: float | None = None,
    u_limits: tuple[float, float] | None = None,
    nsim: int = 1,
) -> Controller:
    """A suite controller, to drive a plant in a loop of your own.

    ``config`` is either a whole run's config (a :class:`~rhonn_mj.config.Config`, a
    ``DictConfig`` or a list of overrides): the controller of that run, built as the
    run builds it (relative degree, control period and input limits of its plant; no
    keyword may be given), or the controller's own settings (its kind's schema, e.g.
    ``compose(...).controller``, or a mapping with ``kind``): then ``relative_degree``,
    ``dt`` [s] and ``u_limits`` (the actuator's range) are needed.

    Use it as the loop does, once per control period ``dt``::

        controller.reset()
        u = controller.step(t, y, reference)[0]   # y sensed, reference (rho + 1,)

    ``step`` returns the (nsim,) applied control, after saturation (a view: copy it to
    keep it), raises ``FloatingPointError`` if the controller's state goes non-finite;
    ``controller.outputs`` holds the row of its named ``controller.signals``.
    """
    from rhonn_mj.config import Config
    from rhonn_mj.runners.exit_status import SettingError

    plant_side = {"relative_degree": relative_degree, "dt": dt, "u_limits": u_limits}
    is_run = isinstance(config, Config | str) or (
        isinstance(config, Sequence) and not hasattr(config, "keys")
    )
    if not is_run and hasattr(config, "keys") and "plant" in config:
        is_run = True  # a composed DictConfig of a whole run
    if is_run:
        given = [name for name, value in plant_side.items() if value is not None]
        if given or nsim != 1:
            raise SettingError(
                f"make_controller: a run's config sets {', '.join(given) or 'nsim'} itself; "
                "pass the controller's settings (config.controller) to choose them"
            )
        return build(config).controller
    missing = [name for name, value in plant_side.items() if value is None]
    if missing:
        raise SettingError(
            f"make_controller: a controller's settings need {', '.join(missing)} "
            "(or pass a whole run's config)"
        )
    from omegaconf.errors import OmegaConfBaseException

    from rhonn_mj.control.registry import make_controller as registry_make
    from rhonn_mj.runners.experiment import _setting_message

    try:
        return registry_make(
            config, relative_degree=relative_degree, dt=dt, u_limits=tuple(u_limits), nsim=nsim
        )
    except (ValueError, TypeError, OmegaConfBaseException) as exc:
        raise SettingError(_setting_message(exc)) from exc
