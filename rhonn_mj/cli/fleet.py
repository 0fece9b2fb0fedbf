"""Many plants, one controller setting: a robustness sweep, and the gathering of its shards.

    rhonn-fleet experiment=heli_course fleet.nsim=64 \
        'fleet.vary=[yaw_inertia,yaw_damping,tail_lag]' fleet.spread=2

writes fleet.json (each plant's parameters and metrics; a summary with percentiles, the
worst plants and the counts diverged and out of M_e), fleet.npz and fleet.png into
Hydra's run directory, with a progress bar on a terminal.

A fleet split over jobs (each samples the same plants and runs its slice)::

    rhonn-fleet ... fleet.num_shards=4 fleet.shard=0 hydra.run.dir=out/s0
    ...             fleet.shard=3 hydra.run.dir=out/s3
    rhonn-fleet --gather out/s0 out/s1 out/s2 out/s3 [--out out]

The last line writes the fleet.json (and .npz, .png) one job would have written into
``--out`` (default: the current directory). All the work is in
:mod:`rhonn_mj.runners.fleet`.

Exit status: 0 (some plants may have diverged: the summary counts them), 1 if every
plant diverged, 2 a bad setting, or for ``--gather`` a shard that is missing, corrupt or
not of the fleet (one line naming the file), 130 stopped by Ctrl-C or SIGTERM (the
recorded steps are written, ``fleet.json`` says ``interrupted``).
"""

from __future__ import annotations

import argparse
import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from rhonn_mj.cli.common import launch
from rhonn_mj.config import register_configs
from rhonn_mj.resources import conf_dir
from rhonn_mj.runners.exit_status import (
    SettingError,
    exit_code,
    hydra_exit_status,
    report_setting_error,
    show_traceback,
)

__all__ = ["gather_main", "main"]

register_configs()


@hydra_exit_status  # Hydra's own errors (a key that does not exist, ...): exit 2
@hydra.main(version_base=None, config_path=str(conf_dir()), config_name="config")
def app(cfg: DictConfig) -> None:
    from rhonn_mj.runners.fleet import run_fleet

    try:
        summary = run_fleet(cfg, out_dir=HydraConfig.get().runtime.output_dir)
    except SettingError as exc:
        if show_traceback():
            raise
        report_setting_error(exc)
        sys.exit(exit_code("setting"))
    except KeyboardInterrupt:  # the runner wrote the recorded steps and said where
        if show_traceback():
            raise
        sys.exit(exit_code("interrupted"))
    if summary["status"] != "ok":
        print(
            f"{summary['status']}: every plant of the fleet ({summary['nsim']}) diverged",
            file=sys.stderr,
        )
        sys.exit(exit_code(summary["status"]))


def gather_main(argv: list[str]) -> int:
    """``rhonn-fleet --gather DIR... [--out DIR]``: join a sharded fleet's outputs."""
    from rhonn_mj.runners.fleet import gather

    parser = argparse.ArgumentParser(
        prog="rhonn-fleet --gather", description="join a sharded fleet's outputs"
    )
    parser.add_argument("directories", nargs="+", help="one shard's output directory each")
    parser.add_argument("--out", default=".", help="where to write fleet.json (default: .)")
    args = parser.parse_args(argv)
    from rhonn_mj.files import DirectoryInUse

    try:
        summary = gather(args.directories, args.out)
    except (ValueError, DirectoryInUse) as exc:
        if show_traceback():
            raise
        print(f"error: {exc}", file=sys.stderr)
        return exit_code("setting")
    if summary["status"] != "ok":
        print(f"{summary['status']}: every plant of the fleet diverged", file=sys.stderr)
        return exit_code(summary["status"])
    return 0


def main() -> None:
    """``rhonn-fleet``: Hydra's arguments, or ``--gather`` and its own."""
    if len(sys.argv) > 1 and sys.argv[1] == "--gather":
        raise SystemExit(gather_main(sys.argv[2:]))
    launch(app)


if __name__ == "__main__":
    main()
