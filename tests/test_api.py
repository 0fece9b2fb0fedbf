"""The public Python API (rhonn_mj.compose, build, simulate, evaluate, make_controller) and
its page, docs/python_api.md, whose python blocks run here as one script."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hydra import initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from markdown_blocks import run_page

import rhonn_mj
from rhonn_mj.runners.experiment import run

ARM = ["experiment=paper_sim1", "sim.duration=1", "metrics.t_start=0.5"]


def test_the_docs_page_runs():
    ns = run_page("python_api.md")
    assert ns["metrics"]["status"] == "ok"
    assert isinstance(ns["cfg"], rhonn_mj.Config) and ns["cfg"].name == "short_arm"
    # the RHONN controller tracks the numpy pendulum it was never tuned on
    assert np.max(np.abs(ns["errors"][-1000:])) < 0.01


def test_evaluate_gives_the_metrics_the_entry_point_writes(tmp_path):
    cfg = rhonn_mj.compose([*ARM, "recording=off"])
    assert isinstance(cfg, rhonn_mj.Config) and cfg.sim.duration == 1.0
    result, metrics = rhonn_mj.evaluate(cfg)
    written = run(cfg, out_dir=tmp_path, quiet=True)
    on_disk = json.loads((tmp_path / "metrics.json").read_text())
    for key in ("status", "rms_tracking_error", "max_tracking_error", "max_abs_u"):
        assert metrics[key] == written[key] == on_disk[key], key
    assert isinstance(result, rhonn_mj.Result) and result.y.shape == (1000,)


def test_every_entry_takes_overrides_a_config_or_a_setup():
    setup = rhonn_mj.build(ARM)
    assert isinstance(setup, rhonn_mj.Setup)
    runs = [
        rhonn_mj.simulate(ARM, compiled=False),
        rhonn_mj.simulate(rhonn_mj.compose(ARM), compiled=False),
        rhonn_mj.simulate(setup, compiled=False),
        rhonn_mj.simulate(setup),  # compiled
        rhonn_mj.evaluate(setup)[0],
    ]
    for r in runs[1:]:
        np.testing.assert_array_equal(r.u, runs[0].u)


def test_compose_leaves_hydras_global_state_as_it_found_it(tmp_path):
    assert not GlobalHydra.instance().is_initialized()
    rhonn_mj.compose(ARM)
    assert not GlobalHydra.instance().is_initialized()
    with initialize_config_dir(config_dir=str(tmp_path), version_base=None):
        outer = GlobalHydra.instance().hydra
        cfg = rhonn_mj.compose(ARM)  # inside an application's Hydra
        assert GlobalHydra.instance().hydra is outer
    assert cfg.name == "paper_sim1"


def test_a_users_config_dir_brings_its_own_presets(tmp_path):
    mine = tmp_path / "my configs, v1"  # a space and a comma: quoted in the search path
    (mine / "controller").mkdir(parents=True)
    (mine / "controller" / "my_pid.yaml").write_text(
        "defaults:\n  - pid_schema\n  - _self_\nkind: pid\nu_max: 12.5\n"
    )
    cfg = rhonn_mj.compose([*ARM, "controller=my_pid"], config_dir=mine)
    assert (cfg.controller.kind, cfg.controller.u_max) == ("pid", 12.5)
    assert rhonn_mj.build(cfg).controller.u_limits[1] == 12.5
    with pytest.raises(rhonn_mj.SettingError, match="controller=my_pid"):
        rhonn_mj.compose([*ARM, "controller=my_pid"])  # not without the directory


@pytest.mark.parametrize(
    "overrides, kwargs, message",
    [
        (["sim.durationx=2"], {}, "bad setting 'sim.durationx'"),
        (["+sim.extra=2"], {}, "sim.extra: no such setting"),
        (["experiment=nope"], {}, "'experiment=nope'.*available: heli_course"),
        (["sim.duration=abc"], {}, "'sim.duration'.*could not be converted"),
        (["sim.duration"], {}, "'sim.duration'"),
        ([3], {}, "overrides must be strings"),
        ([], {"config_dir": "/no/such/dir"}, "config_dir: no such directory '/no/such/dir'"),
    ],
)
def test_a_bad_override_or_config_dir_is_one_line_naming_it(overrides, kwargs, message):
    with pytest.raises(ValueError, match=message) as err:
        rhonn_mj.compose(overrides, **kwargs)
    assert isinstance(err.value, rhonn_mj.SettingError) and "\n" not in str(err.value)


def test_a_bad_value_is_one_line_from_build():
    with pytest.raises(rhonn_mj.SettingError, match="plant.sensor: no sensor named 'nope'"):
        rhonn_mj.build([*ARM, "plant.sensor=nope"])


def test_a_suite_controller_in_a_loop_of_ones_own_is_the_suites_loop():
    setup = rhonn_mj.build(ARM)
    expected = setup.simulate(compiled=False)
    plant, reference, dt = setup.plant, setup.reference, setup.config.sim.control_period
    controller = rhonn_mj.make_controller(ARM)
    assert controller is not setup.controller
    controller.reset()
    plant.reset()
    u = np.empty(len(reference))
    for k in range(len(reference)):
        u[k] = controller.step(k * dt, plant.measure(), reference[k])[0]
        plant.actuate(u[k], setup.disturbance[k])
        plant.advance()
    np.testing.assert_array_equal(u, expected.u)


def test_make_controller_asks_for_what_it_needs():
    cfg = rhonn_mj.compose(ARM)
    with pytest.raises(rhonn_mj.SettingError, match="dt"):
        rhonn_mj.make_controller(cfg, dt=0.01)
    with pytest.raises(rhonn_mj.SettingError, match="relative_degree, dt, u_limits"):
        rhonn_mj.make_controller(cfg.controller)
    limits = dict(relative_degree=2, dt=1e-3, u_limits=(-1, 1))
    with pytest.raises(rhonn_mj.SettingError, match="controller.control_gain must be a list"):
        rhonn_mj.make_controller({"kind": "rhonn", "control_gain": [1.0]}, **limits)
    with pytest.raises(rhonn_mj.SettingError, match="'control_gain' not in 'PIDConfig'"):
        rhonn_mj.make_controller({"kind": "pid", "control_gain": [1.0]}, **limits)
    c = rhonn_mj.make_controller(cfg.controller, relative_degree=2, dt=1e-3, u_limits=(-5, 5))
    assert c.kind == "rhonn" and c.u_limits == (-5.0, 5.0)
