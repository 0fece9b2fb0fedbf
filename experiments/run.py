"""Run one experiment (or a sweep with -m): ``python experiments/run.py experiment=NAME``.

Writes metrics.json, trajectory.npz and run.rrd into Hydra's run directory and exits
non-zero if the run diverged. All the work is in :func:`rhonn_mj.runners.experiment.run`.
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from rhonn_mj.config import register_configs
from rhonn_mj.runners.experiment import run

register_configs()


@hydra.main(
    version_base=None,
    config_path=str(Path(__file__).resolve().parents[1] / "conf"),
    config_name="config",
)
def main(cfg: DictConfig) -> float:
    metrics = run(cfg, out_dir=HydraConfig.get().runtime.output_dir)
    if metrics["status"] != "ok":
        sys.exit(1)
    return metrics["rms_tracking_error"]


if __name__ == "__main__":
    main()
