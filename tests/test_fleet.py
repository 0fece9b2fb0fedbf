"""The fleet runner (mujoco.batch): the same closed loop as one plant, many at once."""

from __future__ import annotations

import json

import numpy as np
import pytest
from test_experiment import _compose

from rhonn_mj.control.rhonn.controller import RHONNController
from rhonn_mj.runners.experiment import build
from rhonn_mj.runners.fleet import run_fleet, sample_parameters, simulate_fleet


def test_a_fleet_of_copies_is_bit_identical_to_the_single_plant_loop():
    setup = build(
        _compose("experiment=heli_course", "sim.duration=2.0", "metrics.t_start=0", "recording=off")
    )
    single = setup.simulate(
        truth=False,
    )
    c = setup.config
    plants = [
        build(
            _compose(
                "experiment=heli_course", "sim.duration=2.0", "metrics.t_start=0", "recording=off"
            )
        ).plant
        for _ in range(3)
    ]
    controller = RHONNController(
        c.controller, relative_degree=3, dt=1e-3, u_limits=setup.plant.ctrl_range, nsim=3
    )
    out = simulate_fleet(
        plants, controller, reference=setup.reference, disturbance=setup.disturbance, nthread=2
    )
    for i in range(3):
        np.testing.assert_array_equal(out["y"][i], single.y)
        np.testing.assert_array_equal(out["x_true"][i], single.x_true)
        np.testing.assert_array_equal(out["u"][i], single.u)
    assert list(out["status"]) == ["ok"] * 3


def test_fleet_parameters_are_seeded_and_within_the_spread():
    from rhonn_mj.config import FleetConfig

    base = {"yaw_inertia": 0.2, "tail_lag": 0.15, "yaw_damping": None}
    cfg = FleetConfig(nsim=200, vary=["yaw_inertia", "tail_lag"], spread=2.0, seed=5)
    a, b = sample_parameters(base, cfg), sample_parameters(base, cfg)
    assert a == b
    inertia = np.array([p["yaw_inertia"] for p in a])
    assert np.all((inertia >= 0.1) & (inertia <= 0.4)) and inertia.std() > 0.03
    with pytest.raises(ValueError, match="fleet.vary.*plant.yaw_damping"):
        sample_parameters(base, FleetConfig(vary=["yaw_damping"]))
    with pytest.raises(ValueError, match="fleet.vary: unknown"):
        sample_parameters(base, FleetConfig(vary=["rotor_rpm"]))


def test_run_fleet_writes_each_plant_and_a_summary(tmp_path):
    cfg = _compose(
        "experiment=heli_course",
        "sim.duration=2.0",
        "metrics.t_start=1.0",
        "recording=off",
        "fleet.nsim=4",
        "fleet.vary=[yaw_inertia,tail_lag]",
    )
    summary = run_fleet(cfg, out_dir=tmp_path, quiet=True)
    saved = json.loads((tmp_path / "fleet.json").read_text())
    assert saved["summary"] == summary and summary["diverged"] == 0
    assert len(saved["runs"]) == 4
    lags = {run["parameters"]["tail_lag"] for run in saved["runs"]}
    assert len(lags) == 4  # four different plants
    assert summary["worst_rms_tracking_error"] < np.radians(1.0)


def test_a_diverging_member_does_not_stop_the_others():
    def arm():
        return build(
            _compose(
                "experiment=paper_sim1", "sim.duration=1.0", "metrics.t_start=0", "recording=off"
            )
        )

    setup = arm()
    plants = [setup.plant, arm().plant]
    controller = RHONNController(
        setup.config.controller, relative_degree=2, dt=1e-3, u_limits=setup.plant.ctrl_range, nsim=2
    )
    controller.x_hat[1] = np.nan  # one member's observer is corrupted
    out = simulate_fleet(
        plants, controller, reference=setup.reference, disturbance=setup.disturbance
    )
    assert list(out["status"]) == ["ok", "diverged"] and out["diverged_at"][1] == 0.0
    single = arm().simulate(truth=False)
    np.testing.assert_array_equal(out["y"][0], single.y)  # the healthy one is unaffected
