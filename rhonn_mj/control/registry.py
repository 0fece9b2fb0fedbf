"""Controller kinds by name: ``controller.kind`` -> the class and its config schema.

Every controller class carries ``kind`` (its name here), ``Config`` (its schema, a
:class:`~rhonn_mj.control.base.ControllerConfig` dataclass whose defaults are the tuned
values) and ``nominal_gain``, and optionally ``needs_truth`` and ``kernel_args()``: the
contract is :class:`~rhonn_mj.sim.protocols.ControllerClass` and
:class:`~rhonn_mj.sim.protocols.Controller`. Only a controller with ``needs_truth =
True`` (the oracle, :mod:`rhonn_mj.control.oracle`) is handed the plant's truth channel;
every other controller is built from its config, the relative degree, the control period
and the input limits, and sees ``(t, y, reference)`` only.

The built-in kinds are :data:`CONTROLLERS`. Controllers from outside the package
(plug-ins, ``docs/own_controller.md``) register without editing it, in either of two
ways, both ``kind = module:Class``:

- an entry point of the group ``rhonn_mj.controllers`` (:data:`ENTRY_POINT_GROUP`) in
  the plug-in's installed package (``[project.entry-points."rhonn_mj.controllers"]``
  ``mypd = "mypkg.ctrl:PD"`` in its ``pyproject.toml``);
- the environment variable ``RHONN_MJ_CONTROLLERS`` (:data:`ENV_VAR`):
  ``mypd=mypkg.ctrl:PD`` (several separated by commas), for a module on the Python path
  that is not installed as a package; a kind named there replaces an installed one.

Discovery is lazy: importing this module reads neither; the first lookup of a kind,
:func:`kinds` or :func:`load_plugins` reads the declarations (once per process; no
plug-in module is imported for that), and a plug-in's module is imported when its kind
is looked up or by :func:`load_plugins`, which :func:`rhonn_mj.config.register_configs`
calls to store each plug-in's schema as ``controller/<kind>_schema``. Each plug-in class
is checked against the contract when it loads
(:func:`~rhonn_mj.sim.protocols.contract_problems`) and each controller it builds
(:func:`~rhonn_mj.sim.protocols.instance_problems`); what is wrong is a
:class:`PluginError` (a ValueError) of one line naming the plug-in, its target and what
is missing, e.g. ``controller plug-in 'mypd' (mypkg.ctrl:PD): missing step(), Config``.
A plug-in that fails to load does not stop the others, nor the built-in kinds: its
error is raised when its kind is used.
"""

from __future__ import annotations

import importlib
import os
import re
from dataclasses import dataclass, is_dataclass
from typing import Any

from rhonn_mj.control.adrc import ADRCController
from rhonn_mj.control.hgo_fl import HGOFLController
from rhonn_mj.control.oracle.computed_torque import ComputedTorqueController
from rhonn_mj.control.pid import PIDController
from rhonn_mj.control.rhonn.controller import RHONNController
from rhonn_mj.sim.protocols import contract_problems, instance_problems, needs_truth

__all__ = [
    "CONTROLLERS",
    "ENTRY_POINT_GROUP",
    "ENV_VAR",
    "PlugIn",
    "PluginError",
    "controller_class",
    "controller_config",
    "discover",
    "kinds",
    "load_plugins",
    "make_controller",
]

#: The built-in kinds -> controller class, in the order tables list them (the oracle last).
CONTROLLERS = {
    cls.kind: cls
    for cls in (
        RHONNController,
        PIDController,
        ADRCController,
        HGOFLController,
        ComputedTorqueController,
    )
}

#: The entry-point group a plug-in package declares its controllers in (name = kind).
ENTRY_POINT_GROUP = "rhonn_mj.controllers"
#: The environment variable naming plug-ins by dotted path: ``kind=module:Class,...``.
ENV_VAR = "RHONN_MJ_CONTROLLERS"

_TARGET = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_][\w.]*$")


class PluginError(ValueError):
    """A controller plug-in that cannot be used; the message is one line naming it."""


@dataclass(frozen=True)
class PlugIn:
    """A controller plug-in found (not loaded): its kind, ``module:Class`` and where it
    was declared (``the entry points of <distribution>`` or :data:`ENV_VAR`)."""

    kind: str
    target: str
    source: str

    @property
    def label(self) -> str:
        return f"controller plug-in {self.kind!r} ({self.target})"


# discovered plug-ins by kind (None: not read yet), their classes, their errors
_found: dict[str, PlugIn] | None = None
_loaded: dict[str, type] = {}
_failed: dict[str, PluginError] = {}


def _entry_points() -> list[PlugIn]:
    from importlib.metadata import entry_points

    found = []
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        dist = getattr(getattr(ep, "dist", None), "name", None) or "an installed package"
        found.append(
            PlugIn(ep.name, ep.value.partition("[")[0].strip(), f"the entry points of {dist}")
        )
    return found


def _from_env() -> list[PlugIn]:
    text = os.environ.get(ENV_VAR, "").strip()
    found = []
    for item in filter(None, (part.strip() for part in text.split(","))):
        kind, sep, target = (s.strip() for s in item.partition("="))
        if not sep:  # no kind: refuse with the item named, for whatever kind is used
            kind, target = "", item
        found.append(PlugIn(kind, target, ENV_VAR))
    return found


def discover(*, refresh: bool = False) -> dict[str, PlugIn]:
    """The plug-ins declared (entry points, then :data:`ENV_VAR`), by kind, read once
    (``refresh``: read again, forgetting what was loaded). Nothing is imported.

    A kind named in :data:`ENV_VAR` replaces an installed entry point of that kind (the
    variable is the process's own choice). A declaration that is malformed, claims a
    built-in kind, or a kind declared twice by entry points or twice in the variable, is
    remembered as that kind's error."""
    global _found
    if _found is not None and not refresh:
        return _found
    _loaded.clear()
    _failed.clear()
    found: dict[str, PlugIn] = {}
    in_env: set[str] = set()
    for plugin in [*_entry_points(), *_from_env()]:
        kind = plugin.kind
        if not kind:
            _failed[""] = PluginError(
                f"{ENV_VAR}: {plugin.target!r} is not of the form kind=module:Class"
            )
            continue
        if plugin.source == ENV_VAR:
            if kind not in in_env and kind in found:  # replaces the installed one
                del found[kind]
                _failed.pop(kind, None)
            in_env.add(kind)
        if not kind.isidentifier():
            _failed[kind] = PluginError(
                f"{plugin.label}: the kind must be an identifier (declared in {plugin.source})"
            )
        elif kind in CONTROLLERS:
            cls = CONTROLLERS[kind]
            _failed[kind] = PluginError(
                f"{plugin.label}, declared in {plugin.source}: the kind {kind!r} is built in "
                f"({cls.__module__}:{cls.__qualname__}); register the plug-in under another name"
            )
        elif kind in found and found[kind].target == plugin.target:
            continue  # the same class declared again
        elif kind in found:
            first = found[kind]
            _failed[kind] = PluginError(
                f"{plugin.label}: the kind {kind!r} is declared twice ({first.target} in "
                f"{first.source}, {plugin.target} in {plugin.source})"
            )
        elif not _TARGET.match(plugin.target):
            _failed[kind] = PluginError(
                f"{plugin.label}: the target must be module:Class (declared in {plugin.source})"
            )
        found.setdefault(kind, plugin)
    _found = found
    return found


def kinds() -> list[str]:
    """Every kind: the built-in ones, then the plug-ins' (not loaded)."""
    return [*CONTROLLERS, *(k for k in discover() if k not in CONTROLLERS)]


def _import_target(plugin: PlugIn):
    module_name, _, attr = plugin.target.partition(":")
    try:
        obj = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        raise PluginError(
            f"{plugin.label}: cannot import module {module_name!r} ({exc}; declared in "
            f"{plugin.source})"
        ) from exc
    except Exception as exc:  # the plug-in's own module failed: say what it raised
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
        raise PluginError(
            f"{plugin.label}: importing {module_name!r} raised {type(exc).__name__}: {first}"
        ) from exc
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise PluginError(
                f"{plugin.label}: module {module_name!r} has no {attr!r} (declared in "
                f"{plugin.source})"
            )
        obj = getattr(obj, part)
    return obj


def _load(kind: str) -> type:
    if kind in _loaded:
        return _loaded[kind]
    if kind in _failed:
        raise _failed[kind]
    plugin = discover()[kind]
    try:
        cls = _import_target(plugin)
        missing = contract_problems(cls)
        if missing:
            raise PluginError(f"{plugin.label}: missing {', '.join(missing)}")
        if cls.kind != kind:
            raise PluginError(
                f"{plugin.label}: the class's kind is {cls.kind!r}, not {kind!r} (the name "
                f"it is declared under in {plugin.source})"
            )
    except PluginError as exc:
        _failed[kind] = exc
        raise
    _loaded[kind] = cls
    return cls


def load_plugins() -> tuple[dict[str, type], dict[str, PluginError]]:
    """Load every plug-in declared: ``(classes, errors)`` by kind (an error is not raised
    here: it is raised when its kind is used)."""
    for kind in discover():
        try:
            _load(kind)
        except PluginError:
            pass
    return dict(_loaded), dict(_failed)


def controller_class(kind: str) -> type:
    """The controller class of ``kind``, built in or a plug-in (loaded and checked now);
    ValueError listing the known kinds, or the plug-in's :class:`PluginError`."""
    found = discover()
    if isinstance(kind, str) and kind in CONTROLLERS:
        if kind in _failed:  # a plug-in claims a built-in kind: say so, do not guess
            raise _failed[kind]
        return CONTROLLERS[kind]
    if isinstance(kind, str) and (kind in found or kind in _failed):
        return _load(kind)
    if "" in _failed:  # a malformed RHONN_MJ_CONTROLLERS entry may be the kind meant
        raise _failed[""]
    raise ValueError(
        f"controller.kind: unknown controller {kind!r}; known: {', '.join(kinds())} "
        f"(a controller of your own: docs/own_controller.md)"
    )


def _label(cls: type) -> str:
    plugin = (_found or {}).get(cls.kind)
    if plugin is not None and cls.kind not in CONTROLLERS:
        return plugin.label
    return f"controller {cls.kind!r} ({cls.__module__}:{cls.__qualname__})"


def controller_config(config: Any):
    """The typed config of a controller: its schema's dataclass, validated.

    ``config`` is a schema instance, or a mapping with ``kind`` (merged into that kind's
    schema, so an unknown key or a wrong type is an error naming it).
    """
    if is_dataclass(config):
        cls = controller_class(getattr(config, "kind", None))
        if not isinstance(config, cls.Config):
            raise ValueError(
                f"controller.kind is {config.kind!r} but the controller settings are those of "
                f"{type(config).__name__}; pick the preset with controller=<preset> (the "
                f"presets of kind {config.kind!r} start from its schema)"
            )
        return config
    from omegaconf import OmegaConf  # only for plain mappings (tests, scripts)

    cls = controller_class(dict(config).get("kind", "rhonn"))
    return OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(cls.Config), config))


def make_controller(
    config: Any,
    *,
    relative_degree: int,
    dt: float,
    u_limits: tuple[float, float],
    nsim: int = 1,
    truth=None,
):
    """Build the controller of ``config.kind``.

    ``truth`` is a callable that returns the plant's truth channel
    (:class:`~rhonn_mj.sim.protocols.TruthChannel`); it is called, and its channel
    handed over, for an oracle (``needs_truth``) only.

    Raises ValueError naming the setting for any bad value, before the first step, and
    :class:`PluginError` for a controller that does not give what the loop needs.
    """
    config = controller_config(config)
    cls = controller_class(config.kind)
    kwargs = dict(relative_degree=relative_degree, dt=dt, u_limits=u_limits, nsim=nsim)
    if needs_truth(cls):
        if truth is None:
            raise ValueError(f"controller.kind={config.kind!r} needs the plant's truth channel")
        kwargs["truth"] = truth()
    controller = cls(config, **kwargs)
    missing = instance_problems(controller, nsim)
    if missing:
        raise PluginError(f"{_label(cls)}: the controller built has no {', '.join(missing)}")
    return controller
