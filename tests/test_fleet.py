"""Fleets: the same closed loop as one plant, many at once; summaries, shards, gathering."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import compose_config, run_script

from rhonn_mj.control.registry import make_controller
from rhonn_mj.plant.mujoco_plant import MujocoPlant
from rhonn_mj.runners import fleet as fleet_module
from rhonn_mj.runners.experiment import Setup, build, resolve_model_path
from rhonn_mj.runners.fleet import (
    WALL_SUMMARY_KEYS,
    gather,
    run_fleet,
    sample_parameters,
    shard_rows,
    simulate_fleet,
)

SHORT = ("sim.duration=1.0", "metrics.t_start=0.5", "recording=off")


def _plant(c, seed, **parameters):
    params = {k: v for k, v in c.plant.parameters().items() if v is not None}
    params.update(parameters)
    return MujocoPlant(
        resolve_model_path(c.plant.mjcf),
        actuator=c.plant.actuator,
        sensor=c.plant.sensor,
        relative_degree=c.plant.relative_degree,
        control_period=c.sim.control_period,
        parameters=params,
        sensor_model=c.sensor,
        seed=seed,
    )


def _controller(setup, nsim):
    c = setup.config
    return make_controller(
        c.controller,
        relative_degree=c.plant.relative_degree,
        dt=c.sim.control_period,
        u_limits=setup.plant.ctrl_range,
        nsim=nsim,
    )


def _single(setup, plant):
    """The Python reference loop on ``plant`` alone, with the setup's reference and
    disturbance (so a plant of another sensor seed sees the same disturbance)."""
    alone = Setup(setup.config, plant, _controller(setup, 1), setup.reference, setup.disturbance)
    return alone.simulate(truth=False, compiled=False)


@pytest.mark.parametrize("controller", ["heli_rho3", "heli_adrc", "heli_pid"])
def test_a_fleet_of_copies_reproduces_single_runs_exactly_with_the_sensor_model_on(controller):
    """Noise (each plant its own seeded stream), quantization and the suite's delay."""
    setup = build(
        compose_config(
            "experiment=heli_course",
            f"controller={controller}",
            "sensor=cheap",
            "sensor.delay_mode=suite",
            "sim.duration=1.5",
            "metrics.t_start=0",
            "recording=off",
        )
    )
    c = setup.config
    seeds = [c.seed + i for i in range(3)]
    plants = [_plant(c, s) for s in seeds]
    out = simulate_fleet(
        plants,
        _controller(setup, 3),
        reference=setup.reference,
        disturbance=setup.disturbance,
        nthread=2,
        columns=None,
    )
    assert out.compiled
    for i, s in enumerate(seeds):
        single = _single(setup, _plant(c, s))
        row = out.result(i)
        assert row.status == single.status == "ok"
        np.testing.assert_array_equal(row.y, single.y)
        np.testing.assert_array_equal(row.x_true, single.x_true)
        np.testing.assert_array_equal(row.outputs, single.outputs)
    assert not np.array_equal(out.y[0], out.y[1])  # the seeds give different noise


def test_a_diverging_member_stops_where_its_single_run_does_and_the_others_run_on():
    setup = build(compose_config("experiment=heli_course", "controller=heli_adrc", *SHORT))
    c = setup.config
    gains = [1.0, 1e13, 1.0, 1.0]  # the second plant's thrust blows MuJoCo up
    plants = [_plant(c, c.seed + i, tail_gain=g) for i, g in enumerate(gains)]
    out = simulate_fleet(
        plants,
        _controller(setup, 4),
        reference=setup.reference,
        disturbance=setup.disturbance,
        columns=None,
    )
    assert list(out.status) == ["ok", "diverged", "ok", "ok"]
    for i, g in enumerate(gains):
        single = _single(setup, _plant(c, c.seed + i, tail_gain=g))
        row = out.result(i)
        assert (row.status, row.diverged_at) == (single.status, single.diverged_at)
        np.testing.assert_array_equal(row.y, single.y)
        np.testing.assert_array_equal(row.outputs, single.outputs)
    assert 0 < out.stop[1] < out.stop[0] == 1000
    python = simulate_fleet(  # the Python loop, all rows in lockstep: the same
        plants,
        _controller(setup, 4),
        reference=setup.reference,
        disturbance=setup.disturbance,
        columns=None,
        compiled=False,
    )
    assert not python.compiled and list(python.status) == list(out.status)
    np.testing.assert_array_equal(python.stop, out.stop)
    for i in range(4):
        np.testing.assert_array_equal(python.result(i).y, out.result(i).y)
        np.testing.assert_array_equal(python.result(i).outputs, out.result(i).outputs)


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


def test_shards_are_contiguous_slices_covering_the_fleet_once():
    from rhonn_mj.config import FleetConfig

    rows = [shard_rows(FleetConfig(nsim=10, shard=i, num_shards=4)) for i in range(4)]
    assert [list(r) for r in rows] == [[0, 1, 2], [3, 4, 5], [6, 7], [8, 9]]
    for bad in (4, -1):
        with pytest.raises(ValueError, match=r"fleet.shard must be an integer in \[0, "):
            shard_rows(FleetConfig(nsim=10, shard=bad, num_shards=4))
    with pytest.raises(ValueError, match="fleet.num_shards must be"):
        shard_rows(FleetConfig(nsim=3, num_shards=4))


def _fleet_cfg(*overrides):
    return compose_config(
        "experiment=heli_course",
        "controller=heli_adrc",
        "sensor=encoder",
        *SHORT,
        "fleet.nsim=10",
        "fleet.vary=[yaw_inertia,tail_lag]",
        "fleet.m_e=0.05",
        *overrides,
    )


def test_run_fleet_writes_each_plant_a_readable_summary_and_a_figure(tmp_path, capsys):
    summary = run_fleet(_fleet_cfg(), out_dir=tmp_path)  # not quiet: prints the summary
    printed = capsys.readouterr()
    assert "p50" in printed.out and "worst #" in printed.out
    assert "\r" not in printed.err  # the progress bar is quiet without a terminal
    saved = json.loads((tmp_path / "fleet.json").read_text())
    assert saved["summary"] == summary and summary["diverged"] == 0 and summary["compiled"]
    assert summary["nsim"] == summary["ok"] == 10 and len(saved["runs"]) == 10
    assert summary["m_e"] == 0.05 and summary["m_e_setting"] == "fleet.m_e"
    assert summary["out_of_m_e"] + summary["within_m_e"] == 10
    rms = summary["rms_tracking_error"]
    assert rms["p50"] <= rms["p90"] <= rms["p99"] <= rms["max"] < np.radians(1.0)
    assert len(summary["worst"]) == 5
    worst = max(saved["runs"], key=lambda r: r["max_tracking_error"])
    assert summary["worst"][0]["index"] == worst["index"]
    assert summary["worst"][0]["max_tracking_error"] == summary["max_tracking_error"]["max"]
    lags = {run["parameters"]["tail_lag"] for run in saved["runs"]}
    assert len(lags) == 10  # ten different plants
    run = saved["runs"][3]
    assert run["index"] == 3 and run["seed"] == 3 and run["metrics"]["control_steps"] == 1000
    with np.load(tmp_path / "fleet.npz") as data:
        assert data["y"].shape == (10, 1000) and list(data["index"]) == list(range(10))
        np.testing.assert_array_equal(
            data["param_tail_lag"], [r["parameters"]["tail_lag"] for r in saved["runs"]]
        )
    assert (tmp_path / "fleet.png").stat().st_size > 10_000
    assert not list(tmp_path.glob(".*partial*"))


def test_a_fleet_sharded_four_ways_gathers_into_the_summary_of_one_job(tmp_path):
    one = run_fleet(_fleet_cfg(), out_dir=tmp_path / "one", quiet=True)
    dirs = []
    for i in (2, 0, 3, 1):  # any order
        d = tmp_path / f"shard{i}"
        part = run_fleet(
            _fleet_cfg(f"fleet.shard={i}", "fleet.num_shards=4"), out_dir=d, quiet=True
        )
        assert part["nsim"] == len(shard_rows(_config(i)))
        dirs.append(d)
    gathered = gather(dirs, tmp_path / "all", quiet=True)
    strip = {k: v for k, v in one.items() if k not in WALL_SUMMARY_KEYS}
    assert {k: v for k, v in gathered.items() if k not in WALL_SUMMARY_KEYS} == strip
    a = json.loads((tmp_path / "one" / "fleet.json").read_text())
    b = json.loads((tmp_path / "all" / "fleet.json").read_text())
    assert a["runs"] == b["runs"] and set(a) == set(b) == {"status", "summary", "runs"}
    with np.load(tmp_path / "one" / "fleet.npz") as x, np.load(tmp_path / "all" / "fleet.npz") as y:
        assert set(x.files) == set(y.files)
        for key in x.files:
            np.testing.assert_array_equal(x[key], y[key], err_msg=key)
    with pytest.raises(ValueError, match=r"missing \[1\]"):
        gather([d for d in dirs if d.name != "shard1"], tmp_path / "bad", quiet=True)
    with pytest.raises(ValueError, match="not a shard"):
        gather([tmp_path / "one"], tmp_path / "bad", quiet=True)


def _config(i):
    from rhonn_mj.config import FleetConfig

    return FleetConfig(nsim=10, shard=i, num_shards=4)


def test_a_bad_shard_index_is_a_named_error_before_any_simulation(tmp_path, monkeypatch):
    def no(*args, **kwargs):
        raise AssertionError("a plant was built or simulated")

    monkeypatch.setattr(fleet_module, "build_plants", no)
    monkeypatch.setattr(fleet_module, "simulate_fleet", no)
    for overrides in (("fleet.shard=4", "fleet.num_shards=4"), ("fleet.shard=-1",)):
        with pytest.raises(ValueError, match=r"fleet.shard must be an integer in \[0, "):
            run_fleet(_fleet_cfg(*overrides), out_dir=tmp_path, quiet=True)
    assert not list(tmp_path.iterdir())


def test_m_e_comes_from_the_supervisor_or_from_fleet_m_e():
    from rhonn_mj.runners.experiment import as_config
    from rhonn_mj.runners.fleet import fleet_m_e

    sup = as_config(compose_config("experiment=paper_sim2"))
    assert fleet_m_e(sup) == (sup.controller.supervisor.m_e, "controller.supervisor.m_e")
    with pytest.raises(ValueError, match="fleet.m_e is set"):
        fleet_m_e(as_config(compose_config("experiment=paper_sim2", "fleet.m_e=0.1")))
    assert fleet_m_e(as_config(compose_config("experiment=heli_course"))) == (None, None)
    rig = as_config(compose_config("experiment=heli_course", "fleet.m_e=0.1"))
    assert fleet_m_e(rig) == (0.1, "fleet.m_e")


def test_the_entry_point_runs_shards_and_gathers_them(tmp_path):
    common = (
        "experiment=heli_course",
        "controller=heli_pid",
        *SHORT,
        "fleet.nsim=4",
        "fleet.vary=[tail_lag]",
    )
    for i in range(2):
        out = run_script(
            "fleet.py",
            *common,
            f"fleet.shard={i}",
            "fleet.num_shards=2",
            f"hydra.run.dir={tmp_path / f's{i}'}",
            cwd=tmp_path,
        )
        assert out.returncode == 0, out.stderr
    out = run_script(
        "fleet.py",
        "--gather",
        str(tmp_path / "s0"),
        str(tmp_path / "s1"),
        "--out",
        str(tmp_path / "all"),
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stderr
    assert json.loads((tmp_path / "all" / "fleet.json").read_text())["summary"]["nsim"] == 4
    bad = run_script(
        "fleet.py",
        *common,
        "fleet.shard=2",
        "fleet.num_shards=2",
        f"hydra.run.dir={tmp_path / 'bad'}",
        cwd=tmp_path,
    )
    assert bad.returncode == 2 and "fleet.shard must be an integer in [0, " in bad.stderr
    assert "Traceback" not in bad.stderr


def test_a_fleet_recording_holds_the_error_bands_and_the_worst_plants(tmp_path):
    from recordings import read, temporal_rows

    from rhonn_mj.recording.fleet_recording import error_bands

    cfg = _fleet_cfg("recording=file", "fleet.nsim=6")
    summary = run_fleet(cfg, out_dir=tmp_path, quiet=True)
    chunks = read(tmp_path / "fleet.rrd")
    assert {"/fleet/error_band", "/fleet/worst/error", "/fleet/worst/output"} <= set(chunks)
    assert temporal_rows(chunks["/fleet/error_band"]) == 1000
    names = [b.to_record_batch() for b in chunks["/fleet/worst/error"]]
    labels = [
        v
        for b in names
        if "SeriesLines:names" in b.schema.names
        for row in b.column("SeriesLines:names").to_pylist()
        for v in row
    ]
    assert labels == [f"#{w['index']}" for w in summary["worst"]]
    e = np.array([[1.0, -2.0, 3.0], [-4.0, 5.0, np.nan]])
    bands = error_bands(e, np.array([3, 2]))
    np.testing.assert_allclose(bands[:, 3], [4.0, 5.0, 3.0])  # max over the live plants
    np.testing.assert_allclose(bands[:, 0], [2.5, 3.5, 3.0])
