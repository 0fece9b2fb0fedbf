"""rhonn_mj: the paper's RHONN controller and its baselines on MuJoCo plants.

The public Python API (docs/python_api.md)::

    import rhonn_mj

    cfg = rhonn_mj.compose(["experiment=paper_sim1", "sim.duration=2"])
    result, metrics = rhonn_mj.evaluate(cfg)

- :func:`compose` a config from overrides (and a directory of your own configs),
- :func:`build` its parts (a :class:`Setup`), :func:`simulate` it (a :class:`Result`),
  :func:`evaluate` it (the result and its metrics),
- :func:`make_controller` a suite controller for a loop of your own;
- :class:`Config`, :class:`Setup`, :class:`Result`, :class:`Signal`, :class:`SettingError`.

The Gymnasium environments are in :mod:`rhonn_mj.envs` (docs/gymnasium.md).

Names are imported when first used (PEP 562), so ``import rhonn_mj`` loads neither
MuJoCo, Hydra, numba nor scipy.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rhonn_mj.api import build, compose, evaluate, make_controller, simulate
    from rhonn_mj.config import Config
    from rhonn_mj.runners.exit_status import SettingError
    from rhonn_mj.runners.experiment import Setup
    from rhonn_mj.sim.protocols import Signal
    from rhonn_mj.sim.result import Result

__all__ = [
    "compose",
    "build",
    "simulate",
    "evaluate",
    "make_controller",
    "Config",
    "Setup",
    "Result",
    "Signal",
    "SettingError",
]

#: public name -> the module that defines it
_EXPORTS = {
    "compose": "rhonn_mj.api",
    "build": "rhonn_mj.api",
    "simulate": "rhonn_mj.api",
    "evaluate": "rhonn_mj.api",
    "make_controller": "rhonn_mj.api",
    "Config": "rhonn_mj.config",
    "Setup": "rhonn_mj.runners.experiment",
    "Result": "rhonn_mj.sim.result",
    "Signal": "rhonn_mj.sim.protocols",
    "SettingError": "rhonn_mj.runners.exit_status",
}


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'rhonn_mj' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # the next access is a plain lookup
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
