"""What every entry point shares: the shipped config dir, the user's, and the exit status.

A user's own config directory reaches every entry point the same way, Hydra's own two:

- ``--config-dir DIR`` (``-cd DIR``): DIR joins the config search path;
- ``hydra.searchpath=[file://DIR,pkg://PACKAGE]``: the same for several directories or
  packages.

Either way a preset in DIR (``DIR/experiment/my_run.yaml``, ``DIR/plant/...``) is chosen
like a shipped one (``experiment=my_run``). The entry points that compose further configs
inside their Hydra app (compare's grid, each tuning trial, the equal-budget tunings) hand
the same search path on (:func:`compose_app`, :func:`search_path_overrides`), which
Hydra's ``compose`` alone would not: it sees ``--config-dir`` but not a
``hydra.searchpath`` given on the command line. A directory that does not exist is one
line and exit status 2 before Hydra starts (:func:`check_config_dirs`).

:func:`launch` is what every Hydra entry point's ``main`` does around its app: the
checks before Hydra starts (a missing plugin, a user config dir or a preset that does
not exist), and a sweep stopped by Ctrl-C or SIGTERM as exit status 130. A single run
composes its config once (:func:`single_compose`), where ``@hydra.main`` composes it twice.
"""

from __future__ import annotations

import contextlib
import gc
import importlib.util
import sys
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

from rhonn_mj.resources import conf_dir
from rhonn_mj.runners.exit_status import (
    EXIT_CODES,
    SettingError,
    interrupted_line,
    report_setting_error,
    show_traceback,
)
from rhonn_mj.runners.search_path import compose_app, search_path_overrides, user_search_path

__all__ = [
    "check_config_dirs",
    "compose_app",
    "compose_config",
    "config_dirs",
    "launch",
    "search_path_overrides",
    "single_compose",
    "user_search_path",
]

# --------------------------------------------------------------------------- the command line


def _config_dir_args(argv: Sequence[str]) -> list[str]:
    """The values of ``--config-dir``/``-cd`` in ``argv`` (Hydra's own flags)."""
    found = []
    for i, arg in enumerate(argv):
        if arg in ("--config-dir", "-cd") and i + 1 < len(argv):
            found.append(argv[i + 1])
        elif arg.startswith("--config-dir="):
            found.append(arg.partition("=")[2])
    return found


def _searchpath_args(argv: Sequence[str]) -> list[str]:
    """The entries of a ``hydra.searchpath=[...]`` override in ``argv``."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    lines = [a for a in argv if a.lstrip("+").startswith("hydra.searchpath=")]
    entries: list[str] = []
    for override in OverridesParser.create().parse_overrides(lines) if lines else ():
        value = override.value()
        entries += [str(v) for v in value] if isinstance(value, list) else [str(value)]
    return entries


def _entry_dir(entry: str) -> Path | None:
    """The directory of a search-path entry (``file://DIR``, ``DIR``, ``pkg://PACKAGE``),
    None if there is none."""
    scheme, sep, rest = entry.partition("://")
    if not sep:
        scheme, rest = "file", entry
    if scheme == "file":
        return Path(rest) if Path(rest).is_dir() else None
    if scheme == "pkg":
        package, _, sub = rest.partition("/")
        try:
            spec = importlib.util.find_spec(package)
        except (ImportError, ValueError):
            return None
        for location in (spec.submodule_search_locations or []) if spec else []:
            path = Path(location) / sub
            if path.is_dir():
                return path
        return None
    return None  # structured:// and others are Hydra's own


def check_config_dirs(argv: Sequence[str]) -> list[Path]:
    """The user's config directories named in ``argv`` (``--config-dir``, ``-cd``,
    ``hydra.searchpath``); raise :class:`SettingError` naming one that does not exist."""
    dirs = []
    for value in _config_dir_args(argv):
        path = Path(value).expanduser()
        if not path.is_dir():
            raise SettingError(f"--config-dir: no such directory {str(path.resolve())!r}")
        dirs.append(path.resolve())
    try:
        entries = _searchpath_args(argv)
    except Exception:  # a malformed override: left to Hydra, which names it
        entries = []
    for entry in entries:
        path = _entry_dir(entry)
        if path is None:
            raise SettingError(
                f"hydra.searchpath: {entry!r} is not an existing directory "
                "(file://DIR or DIR) or package (pkg://PACKAGE)"
            )
        dirs.append(path.resolve())
    return dirs


def config_dirs(extra: Iterable[str | Path] = ()) -> list[Path]:
    """The shipped config dir, then the user's: ``extra`` entries (paths or search-path
    entries), or, inside a Hydra app, its :func:`user_search_path`. For the entry points
    that read a preset file themselves (the tune and controller presets of the equal
    budget)."""
    entries = list(extra) if extra else user_search_path()
    dirs = [conf_dir()]
    for entry in entries:
        path = entry if isinstance(entry, Path) else _entry_dir(str(entry))
        if path is not None and path not in dirs:
            dirs.append(path)
    return dirs


def compose_config(
    config_name: str = "config",
    overrides: Sequence[str] = (),
    search_path: Sequence[str] = (),
) -> Any:
    """A config composed outside any Hydra app (bench, scripts): the shipped conf dir,
    plus ``search_path`` entries (``file://DIR``, ``pkg://PACKAGE``)."""
    from hydra import compose, initialize_config_dir

    from rhonn_mj.config import register_configs

    register_configs()
    with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
        extra = search_path_overrides(list(search_path))
        return compose(config_name, overrides=[*overrides, *extra])


# --------------------------------------------------------------------------- one compose


@contextlib.contextmanager
def single_compose() -> Iterator[None]:
    """Within it, a single run of a ``@hydra.main`` app composes its config once.

    Hydra 1.3 composes the config twice for a run: once to read ``hydra.mode`` (in
    multirun mode, unchecked, any error taken as "not set"), once for the run itself
    (``hydra.mode=RUN`` appended to the overrides when the config does not set the
    mode). Here the first composition is the run's own (run mode, checked); the second
    is that config with the one override ``hydra.mode=RUN`` applied and recorded as
    Hydra's composition does it (``hydra.overrides.hydra``), so the config, the files in
    ``.hydra/`` and the logging are those of the two compositions. Where the first fails
    (a bad override, a sweep's ``a=1,2`` without ``-m``), Hydra's own two follow, with
    Hydra's own messages; a later composition (``--cfg``, a sweep's jobs) is Hydra's own.
    ``tests/test_entry_point.py`` checks that the files are those of Hydra's two.
    """
    from hydra._internal.config_loader_impl import ConfigLoaderImpl
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.types import RunMode

    original = ConfigLoaderImpl.load_configuration
    cached: dict[str, Any] = {}
    mode_override = "hydra.mode=RUN"

    def load_configuration(
        self,
        config_name,
        overrides,
        run_mode,
        from_shell=True,
        validate_sweep_overrides=True,
    ):
        args = (config_name, list(overrides))
        if run_mode == RunMode.MULTIRUN and not validate_sweep_overrides and not cached:
            # Hydra.get_mode: compose the run's own config instead, and keep it
            cached["args"] = args
            try:
                cfg = original(self, config_name, overrides, RunMode.RUN, from_shell)
            except Exception:
                cached["cfg"] = None
                return original(self, config_name, overrides, run_mode, from_shell, False)
            # a config that sets hydra.mode: MULTIRUN sweeps; its jobs compose their own
            cached["cfg"] = None if cfg.hydra.mode == RunMode.MULTIRUN else cfg
            return cfg
        cfg = cached.pop("cfg", None)
        if cfg is not None and run_mode == RunMode.RUN and validate_sweep_overrides:
            name, kept = cached["args"]
            if args == (name, kept):  # the config sets hydra.mode: RUN itself
                return cfg
            if args == (name, [*kept, mode_override]):  # as the composition applies it
                parsed = OverridesParser.create().parse_overrides([mode_override])
                ConfigLoaderImpl._apply_overrides_to_config(parsed, cfg)
                cfg.hydra.overrides.hydra.append(mode_override)
                return cfg
        return original(
            self, config_name, overrides, run_mode, from_shell, validate_sweep_overrides
        )

    ConfigLoaderImpl.load_configuration = load_configuration
    try:
        yield
    finally:
        ConfigLoaderImpl.load_configuration = original


# --------------------------------------------------------------------------- main


def _bad_setting(exc: SettingError) -> None:
    print(f"error: {exc}", file=sys.stderr)
    sys.exit(EXIT_CODES["setting"])


def launch(
    app: Callable[[], Any],
    *,
    plugins: Iterable[tuple[str, str]] = (),
    presets: str | None = None,
    argv: Sequence[str] | None = None,
) -> None:
    """Run the ``@hydra.main`` function ``app`` as an entry point.

    Before Hydra starts (whose own messages for these exit 1 and do not name the
    package): a plugin the command line or ``plugins`` (``(group, name)``, the config's
    default) needs and that is not installed, a user config dir that does not exist
    (:func:`check_config_dirs`), a ``presets=NAME`` on the command line that names no
    preset of group ``presets`` in the shipped or the user's dirs: one line, exit 2.
    A sweep stopped by Ctrl-C or SIGTERM exits 130 (a single run says so itself).
    """
    from rhonn_mj.runners.tune import check_plugins, check_preset

    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        dirs = check_config_dirs(argv)
    except SettingError as exc:
        _bad_setting(exc)
    try:
        check_plugins(argv, plugins)
        if presets is not None:
            check_preset(argv, [conf_dir(), *dirs], presets)
    except SettingError as exc:
        report_setting_error(exc)
        sys.exit(EXIT_CODES["setting"])
    gc.freeze()  # what is imported lives as long as the process: no collection sees it
    sweep = any(a in ("-m", "--multirun") for a in argv)
    try:
        with contextlib.nullcontext() if sweep else single_compose():
            app()
    except KeyboardInterrupt as exc:  # a sweep stopped by a signal (a single run exits itself)
        if show_traceback():
            raise
        print(interrupted_line(exc), file=sys.stderr)
        sys.exit(EXIT_CODES["interrupted"])
    finally:
        # The interpreter's last full collection walks every object numba, Hydra and
        # OmegaConf made (a quarter of a second here); frozen, they are left to the exit.
        gc.freeze()
