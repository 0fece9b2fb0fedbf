"""Every controller on the same plants and sensors: ``rhonn-compare hydra.run.dir=DIR``.

Runs the grid of ``conf/compare.yaml`` in this one process (``tuned=FILE`` adds the
settings of a tuned.yaml of ``rhonn-equal-budget``) and writes ``DIR/comparison.csv``,
``DIR/comparison.md`` and ``DIR/comparison.png`` (:mod:`rhonn_mj.runners.compare`),
each row as soon as it finishes. Ctrl-C or SIGTERM keeps the finished rows (exit status
130); ``resume=true`` then runs the rest of the same grid. A directory holding any tool's
results is refused. The cells that did not end ok are listed at the end; if none ended
ok the exit status is the worst of theirs (1 diverged, 3 error), else 0.
Every run of the grid is composed on the app's search path: a user's config dir
(``--config-dir DIR``, ``hydra.searchpath=[file://DIR]``) gives both the grid and its
presets.
"""

from __future__ import annotations

import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from rhonn_mj.cli.common import compose_app, config_dirs, launch
from rhonn_mj.config import register_configs
from rhonn_mj.resources import conf_dir
from rhonn_mj.runners.exit_status import (
    exit_code,
    hydra_exit_status,
    report_setting_error,
    show_traceback,
)

__all__ = ["main"]

register_configs()


@hydra_exit_status  # Hydra's own errors (a key that does not exist, ...): exit 2
@hydra.main(version_base=None, config_path=str(conf_dir()), config_name="compare")
def app(cfg: DictConfig) -> None:
    from rhonn_mj.files import DirectoryInUse
    from rhonn_mj.runners.compare import CompareConfig, not_ok, run_comparison

    config = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(CompareConfig), cfg))
    try:
        rows = run_comparison(
            config,
            compose=lambda overrides: compose_app("config", overrides),
            out_dir=HydraConfig.get().runtime.output_dir,
            conf_dirs=config_dirs(),
        )
    except (ValueError, DirectoryInUse) as exc:  # a bad grid or tuned file, before any run
        if show_traceback():
            raise
        report_setting_error(exc)
        sys.exit(exit_code("setting"))
    except KeyboardInterrupt:  # the finished rows are written (the runner said where)
        if show_traceback():
            raise
        sys.exit(exit_code("interrupted"))
    failed = not_ok(rows)
    if failed:
        print(f"{len(failed)} of {len(rows)} cells did not end ok:", file=sys.stderr)
        for r in failed:
            print(
                f"  {r['status']}: {r['family']} {r['case']} {r['plant']} {r['sensor']} "
                f"{r['preset']} {r['overrides']}".rstrip()
                + (f" ({r['message']})" if r.get("message") else ""),
                file=sys.stderr,
            )
    if rows and len(failed) == len(rows):
        print("error: no cell of the comparison ended ok", file=sys.stderr)
        sys.exit(max(exit_code(r["status"]) for r in failed))


def main() -> None:
    """``rhonn-compare``: the arguments are Hydra's (``sys.argv``)."""
    launch(app)


if __name__ == "__main__":
    main()
