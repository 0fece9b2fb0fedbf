"""The supervisor on the MuJoCo arm: harmless where it is not needed, decisive where it is."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir

from rhonn_mj.config import register_configs
from rhonn_mj.runners.experiment import run

ROOT = Path(__file__).resolve().parents[1]


def _run(tmp_path, name, *overrides):
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        cfg = compose("config", overrides=["recording=off", *overrides])
    run(cfg, out_dir=tmp_path / name, quiet=True)
    traj = np.load(tmp_path / name / "trajectory.npz")
    return traj["time"], traj["reference"][:, 0] - traj["x_true"][:, 0], traj


def test_supervisor_keeps_error_inside_m_e_from_poor_initial_weights(tmp_path):
    horizon = ["sim.duration=3.0", "metrics.t_start=1"]
    _, e_sup, traj = _run(tmp_path, "sup", "experiment=supervisor_poor_init", *horizon)
    _, e_off, _ = _run(
        tmp_path,
        "off",
        "experiment=supervisor_poor_init",
        "controller.supervisor.enabled=false",
        *horizon,
    )
    m_e = 0.05
    assert np.abs(e_sup).max() < m_e  # measured 39 mrad
    assert np.abs(e_off).max() > 4 * m_e  # measured 289 mrad without the supervisor
    assert traj["indicator"].max() > 0.1  # it did engage (peak 0.50: |e| reached a + (M_e - a) / 2)


def test_supervisor_stays_off_and_changes_nothing_when_not_needed(tmp_path):
    horizon = ["sim.duration=4.0", "metrics.t_start=1"]
    _, e_sup, traj = _run(tmp_path, "sup", "experiment=paper_sim2", *horizon)
    _, e_off, _ = _run(tmp_path, "off", "experiment=paper_sim1_disturbed", *horizon)
    late = slice(1000, None)
    assert np.abs(e_sup[late]).max() < 0.025  # below a: the indicator stays at 0
    np.testing.assert_allclose(e_sup[late], e_off[late], atol=1e-9)
