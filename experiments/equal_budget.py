"""Every controller tuned with the same budget, for the comparison.

    python experiments/equal_budget.py hydra.run.dir=DIR [budget.n_trials=30]
    python experiments/compare.py hydra.run.dir=DIR2 tuned=DIR/tuned.yaml

Tunes every preset of ``budget.tune`` in ``conf/compare.yaml`` with ``budget.n_trials``
Optuna trials (``experiments/tune.py``, one after another) and writes
``DIR/tuned.yaml``, the best setting of each; ``compare.py tuned=...`` adds those settings
to the grid as rows of their own and an equal-budget table
(:mod:`rhonn_mj.runners.equal_budget`). Needs the Optuna sweeper (extra ``cluster``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from rhonn_mj.config import register_configs
from rhonn_mj.runners.compare import CompareConfig
from rhonn_mj.runners.equal_budget import run_budget
from rhonn_mj.runners.exit_status import exit_code, hydra_exit_status, report_setting_error
from rhonn_mj.runners.tune import require_plugins

register_configs()
CONF = Path(__file__).resolve().parents[1] / "conf"


@hydra_exit_status  # Hydra's own errors (a key that does not exist, ...): exit 2
@hydra.main(version_base=None, config_path=str(CONF), config_name="compare")
def main(cfg: DictConfig) -> None:
    config = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(CompareConfig), cfg))
    try:
        run_budget(
            config.budget,
            config.families,
            out_dir=HydraConfig.get().runtime.output_dir,
            overrides=list(config.overrides),
        )
    except ValueError as exc:  # a bad budget setting, before any tuning
        report_setting_error(exc)
        sys.exit(exit_code("setting"))
    except RuntimeError as exc:  # a tuning failed: its preset and its last lines
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(exit_code("error"))


if __name__ == "__main__":
    require_plugins([], needed=[("hydra/sweeper", "optuna")])
    main()
