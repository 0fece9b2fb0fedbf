"""Every controller tuned with the same budget, for the comparison.

    rhonn-equal-budget hydra.run.dir=DIR [budget.n_trials=30]
    rhonn-compare hydra.run.dir=DIR2 tuned=DIR/tuned.yaml

Tunes every preset of ``budget.tune`` in ``conf/compare.yaml`` with ``budget.n_trials``
Optuna trials (``rhonn-tune``, one after another, each with this run's config search
path) and writes ``DIR/tuned.yaml``, the best setting of each; ``rhonn-compare
tuned=...`` adds those settings to the grid as rows of their own and an equal-budget
table (:mod:`rhonn_mj.runners.equal_budget`). Needs the Optuna sweeper (extra
``cluster``).
"""

from __future__ import annotations

import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from rhonn_mj.cli.common import config_dirs, launch, search_path_overrides, user_search_path
from rhonn_mj.config import register_configs
from rhonn_mj.resources import conf_dir
from rhonn_mj.runners.exit_status import exit_code, hydra_exit_status, report_setting_error

__all__ = ["main"]

register_configs()


@hydra_exit_status  # Hydra's own errors (a key that does not exist, ...): exit 2
@hydra.main(version_base=None, config_path=str(conf_dir()), config_name="compare")
def app(cfg: DictConfig) -> None:
    from rhonn_mj.runners.compare import CompareConfig
    from rhonn_mj.runners.equal_budget import run_budget

    config = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(CompareConfig), cfg))
    try:
        run_budget(
            config.budget,
            config.families,
            out_dir=HydraConfig.get().runtime.output_dir,
            overrides=[*config.overrides, *search_path_overrides(user_search_path())],
            conf_dirs=config_dirs(),
        )
    except ValueError as exc:  # a bad budget setting, before any tuning
        report_setting_error(exc)
        sys.exit(exit_code("setting"))
    except RuntimeError as exc:  # a tuning failed: its preset and its last lines
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(exit_code("error"))


def main() -> None:
    """``rhonn-equal-budget``: the arguments are Hydra's (``sys.argv``)."""
    launch(app, plugins=[("hydra/sweeper", "optuna")])


if __name__ == "__main__":
    main()
