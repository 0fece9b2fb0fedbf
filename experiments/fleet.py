"""Many plants, one controller setting, in lockstep (mujoco.batch): a robustness sweep.

    python experiments/fleet.py experiment=heli_course fleet.nsim=64 \
        'fleet.vary=[yaw_inertia,yaw_damping,tail_lag]' fleet.spread=2

Writes fleet.json (each plant's parameters and errors, and a summary) and fleet.npz into
Hydra's run directory. All the work is in :func:`rhonn_mj.runners.fleet.run_fleet`.
"""

from __future__ import annotations

from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from rhonn_mj.config import register_configs
from rhonn_mj.runners.fleet import run_fleet

register_configs()


@hydra.main(
    version_base=None,
    config_path=str(Path(__file__).resolve().parents[1] / "conf"),
    config_name="config",
)
def main(cfg: DictConfig) -> None:
    run_fleet(cfg, out_dir=HydraConfig.get().runtime.output_dir)


if __name__ == "__main__":
    main()
