"""Every controller on the same plants and sensors.

    python experiments/compare.py hydra.run.dir=DIR

Runs the grid of ``conf/compare.yaml`` in this one process (``tuned=FILE`` adds the
settings of a tuned.yaml of ``experiments/equal_budget.py``) and writes
``DIR/comparison.csv``, ``DIR/comparison.md`` and ``DIR/comparison.png``
(:mod:`rhonn_mj.runners.compare`).
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra import compose
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from rhonn_mj.config import register_configs
from rhonn_mj.runners.compare import CompareConfig, run_comparison
from rhonn_mj.runners.exit_status import exit_code, hydra_exit_status, report_setting_error

register_configs()


@hydra_exit_status  # Hydra's own errors (a key that does not exist, ...): exit 2
@hydra.main(
    version_base=None,
    config_path=str(Path(__file__).resolve().parents[1] / "conf"),
    config_name="compare",
)
def main(cfg: DictConfig) -> None:
    config = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(CompareConfig), cfg))
    try:
        run_comparison(
            config,
            compose=lambda overrides: compose("config", overrides=overrides),
            out_dir=HydraConfig.get().runtime.output_dir,
        )
    except ValueError as exc:  # a bad grid or tuned file, named before any run
        report_setting_error(exc)
        sys.exit(exit_code("setting"))


if __name__ == "__main__":
    main()
