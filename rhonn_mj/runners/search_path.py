"""The config search path of a running Hydra app, handed on to the configs it composes.

A user's config directory joins Hydra's search path by ``--config-dir DIR`` or
``hydra.searchpath=[file://DIR]``. Hydra's ``compose`` inside the app sees the first but
not the second (``hydra.searchpath`` is applied to the app's own config only), so every
config composed inside an app (compare's grid, each tuning trial, the tuning's checks)
is composed with the user's entries as a ``hydra.searchpath`` override
(:func:`compose_app`), and a child process gets the same override
(:func:`search_path_overrides`, the equal budget's tunings).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

__all__ = ["compose_app", "search_path_overrides", "user_search_path"]

#: Hydra's providers of the search-path entries a user adds (``--config-dir``, and
#: ``hydra.searchpath`` from the command line or a primary config).
_USER_PROVIDERS = ("command-line", "hydra.searchpath in command-line", "hydra.searchpath in main")


def user_search_path(hydra_node: Any = None) -> list[str]:
    """The search-path entries the user added (``--config-dir``, ``hydra.searchpath``),
    as ``scheme://path``: from ``hydra_node`` (a composed config's ``hydra`` node), else
    from the running app's :class:`~hydra.core.hydra_config.HydraConfig`; ``[]`` outside
    an app."""
    if hydra_node is None:
        from hydra.core.hydra_config import HydraConfig

        if not HydraConfig.initialized():
            return []
        hydra_node = HydraConfig.get()
    sources = hydra_node.runtime.get("config_sources") or []
    entries = []
    for source in sources:
        if source.provider in _USER_PROVIDERS:
            entry = f"{source.schema}://{source.path}"
            if entry not in entries:
                entries.append(entry)
    return entries


def search_path_overrides(entries: Sequence[str]) -> list[str]:
    """``["hydra.searchpath=[...]"]`` for ``entries`` (none if empty): the override that
    gives a ``compose`` call or a child process the same search path."""
    if not entries:
        return []
    quoted = ",".join("'" + e.replace("\\", "\\\\").replace("'", "\\'") + "'" for e in entries)
    return [f"hydra.searchpath=[{quoted}]"]


def compose_app(config_name: str, overrides: Sequence[str], hydra_node: Any = None) -> Any:
    """Hydra's ``compose`` inside a running app, on the app's own search path (the
    user's config dirs included, :func:`user_search_path`)."""
    from hydra import compose

    extra = search_path_overrides(user_search_path(hydra_node))
    return compose(config_name, overrides=[*overrides, *extra])
