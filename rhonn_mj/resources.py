"""Where the shipped configs and models are, in a clone and in an installed wheel.

The repository keeps ``conf/`` and ``models/`` at its top level; the build maps them
into the wheel as ``rhonn_mj/conf`` and ``rhonn_mj/models`` (``pyproject.toml``,
``[tool.setuptools.package-dir]``). So an installed package finds them beside its own
modules, and a clone (or an editable install of one) finds them beside the package
folder. Nothing here depends on the working directory.

A relative MJCF path of a plant config (``plant.mjcf``; the shipped presets name
``models/<plant>/<plant>.xml``) is looked up from the working directory first (a user's
own model), then among the shipped models (:func:`resolve_model_path`).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

__all__ = ["conf_dir", "models_dir", "resolve_model_path"]

_PACKAGE = Path(__file__).resolve().parent


def _shipped(name: str, marker: str) -> Path:
    """``rhonn_mj/<name>`` in a wheel, else ``<clone>/<name>``: the first holding ``marker``."""
    for candidate in (_PACKAGE / name, _PACKAGE.parent / name):
        if (candidate / marker).exists():
            return candidate
    raise FileNotFoundError(
        f"the shipped {name}/ folder is missing (looked in {_PACKAGE / name} and "
        f"{_PACKAGE.parent / name}): reinstall rhonn_mj"
    )


@cache
def conf_dir() -> Path:
    """The shipped Hydra config directory (the one holding ``config.yaml``), absolute."""
    return _shipped("conf", "config.yaml")


@cache
def models_dir() -> Path:
    """The shipped MJCF models directory (one folder per plant), absolute."""
    return _shipped("models", "single_link_arm")


def resolve_model_path(path: str | Path) -> Path:
    """The MJCF file ``path`` names.

    An absolute path is returned as is. A relative path is taken from the working
    directory if it exists there; else from the shipped models: ``models/<rest>`` (as the
    plant presets write it) is ``models_dir() / <rest>``, any other relative path
    ``models_dir() / path``. A path found nowhere is returned as given, so the plant's
    error names it as the user wrote it.
    """
    p = Path(path)
    if p.is_absolute() or p.exists():
        return p
    parts = p.parts
    rest = Path(*parts[1:]) if len(parts) > 1 and parts[0] == "models" else p
    shipped = models_dir() / rest
    return shipped if shipped.exists() else p
