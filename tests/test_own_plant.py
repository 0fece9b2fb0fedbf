"""Bring your own plant: the guards before the first step, ``plant.sensor=auto``, the
model options, and the output's unit taken from the model (docs/own_plant.md).

tests/assets/cart_pole_foreign.xml is a cart-pole written in another project's style:
RK4 at a 10 ms timestep, a geared motor on the cart, one sensor, on the pole's hinge.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
from conftest import compose_config, run_script

from rhonn_mj.control.normal_form import check_sampled_loop
from rhonn_mj.runners.experiment import build, run

ASSETS = Path(__file__).resolve().parent / "assets"
FOREIGN = ASSETS / "cart_pole_foreign.xml"
CART = ASSETS / "cart.xml"  # a cart with jointpos `cart_pos` and jointvel `cart_vel`
SHORT = ("sim.duration=1.0", "metrics.t_start=0.5", "recording=off")
# What the foreign model needs for this suite: another integrator and a 1 ms timestep.
FIXED = ("plant.integrator=euler", "plant.timestep=0.001")


def _foreign(*overrides: str):
    return compose_config(
        "experiment=paper_sim1",
        "plant=mjcf",
        f"plant.mjcf={FOREIGN}",
        "plant.actuator=push",
        *SHORT,
        *overrides,
    )


def test_a_sensor_on_another_joint_than_the_actuated_one_is_refused():
    with pytest.raises(
        ValueError,
        match=r"plant\.sensor: 'pole_angle' measures joint 'hinge', but actuator 'push' moves "
        r"joint 'slider'.*plant\.sensor=auto",
    ):
        build(_foreign(*FIXED, "plant.sensor=pole_angle"))


def test_a_sensor_of_another_kind_is_refused():
    cfg = compose_config(
        "experiment=paper_sim1",
        "plant=mjcf",
        f"plant.mjcf={CART}",
        "plant.actuator=push",
        "plant.sensor=cart_vel",
        *SHORT,
    )
    with pytest.raises(ValueError, match=r"plant\.sensor: 'cart_vel' is a jointvel sensor"):
        build(cfg)


def test_the_entry_point_refuses_the_pole_sensor_in_one_line_before_any_file(tmp_path):
    proc = run_script(
        "run.py",
        "experiment=paper_sim1",
        "plant=mjcf",
        f"plant.mjcf={FOREIGN}",
        "plant.actuator=push",
        "plant.sensor=pole_angle",
        *FIXED,
        *SHORT,
        f"hydra.run.dir={tmp_path / 'run'}",
        cwd=tmp_path,
    )
    assert proc.returncode == 2
    first, *rest = proc.stderr.strip().splitlines()
    assert first.startswith("error: plant.sensor: 'pole_angle' measures joint 'hinge'")
    assert "Traceback" not in proc.stderr and len(rest) <= 1  # the HYDRA_FULL_ERROR hint
    assert not (tmp_path / "run" / "metrics.json").exists()


def test_auto_adds_a_jointpos_sensor_on_the_actuated_joint():
    setup = build(_foreign(*FIXED, "plant.sensor=auto"))
    plant = setup.plant
    assert plant.sensor_added and plant.sensor_name == "slider_pos"
    plant.actuate(5.0)
    for _ in range(50):
        plant.advance()
    q = plant.data.qpos[plant.qpos_adr]
    assert abs(q) > 1e-3 and plant.measure() == q  # it reads the cart, not the pole


def test_auto_takes_the_model_s_own_jointpos_sensor_when_there_is_one():
    cfg = compose_config(
        "experiment=paper_sim1", "plant=mjcf", f"plant.mjcf={CART}", "plant.actuator=push", *SHORT
    )  # conf/plant/mjcf.yaml: sensor auto
    plant = build(cfg).plant
    assert plant.sensor_name == "cart_pos" and not plant.sensor_added


@pytest.mark.parametrize(
    ("overrides", "match"),
    [
        (("plant.sensor=auto",), r"plant\.integrator: the model's RK4 integrator.*implicitfast"),
        (
            ("plant.sensor=auto", "plant.integrator=euler"),
            r"sim\.control_period \(0\.001 s\).*timestep \(0\.01 s; plant\.timestep sets it\)",
        ),
        (("plant.integrator=rk4",), r"plant\.integrator must be one of \['euler'"),
        (("plant.timestep=-1",), r"plant\.timestep must be a finite number > 0"),
    ],
)
def test_what_the_foreign_model_lacks_is_named(overrides, match):
    with pytest.raises(ValueError, match=match):
        build(_foreign(*overrides))


def test_a_slide_gives_metres_in_metrics_json_and_the_printout(tmp_path, capsys):
    metrics = run(_foreign(*FIXED, "plant.sensor=auto"), out_dir=tmp_path)
    printed = capsys.readouterr().out
    saved = json.loads((tmp_path / "metrics.json").read_text())
    assert saved["unit"] == metrics["unit"] == "m"
    assert saved["units"]["rms_tracking_error"] == "m"
    assert saved["units"]["rms_observer_error"] == ["m", "m/s"]
    rms_line = next(line for line in printed.splitlines() if "rms tracking error" in line)
    assert rms_line.rstrip().endswith(" m")
    assert "m/s]" in printed
    assert str(np.load(tmp_path / "trajectory.npz")["unit"]) == "m"


def test_a_hinge_gives_radians(tmp_path):
    metrics = run(compose_config("experiment=paper_sim1", *SHORT), out_dir=tmp_path, quiet=True)
    assert metrics["unit"] == "rad" and metrics["units"]["max_tracking_error"] == "rad"


@pytest.mark.skipif(
    importlib.util.find_spec("gymnasium") is None, reason="gymnasium is not installed"
)
def test_gymnasium_s_inverted_pendulum_runs_as_docs_own_plant_md_says(tmp_path):
    """The recipe of docs/own_plant.md on a model of another project, unedited."""
    origin = Path(importlib.util.find_spec("gymnasium").origin).parent
    model = origin / "envs" / "mujoco" / "assets" / "inverted_pendulum.xml"
    cfg = compose_config(
        "experiment=paper_sim1",
        "plant=mjcf",
        f"plant.mjcf={model}",
        "plant.actuator=slide",
        "plant.integrator=implicitfast",
        "plant.timestep=0.001",
        "reference.amplitude=0.2",
        "sim.duration=3",
        "metrics.t_start=1.5",
        "recording=off",
    )
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "ok" and metrics["tracking"] == "good"
    assert metrics["unit"] == "m" and metrics["rms_tracking_error"] < 0.01  # on a 0.2 m sine


# -- observers unstable at the control period ------------------------------------------
@pytest.mark.parametrize(
    ("controller", "setting"),
    [
        ("rhonn", "controller.observer_gain"),
        ("hgo_fl", "controller.observer_gain"),
        ("adrc", "controller.observer_bandwidth"),
    ],
)
def test_an_observer_unstable_at_the_control_period_is_refused(controller, setting):
    """Poles at -200 rad/s, Euler at 20 ms: |1 - 200 x 0.02| = 3."""
    cfg = compose_config("experiment=paper_sim1", f"controller={controller}", *SHORT)
    build(cfg)  # stable at the presets' 1 ms
    slow = compose_config(
        "experiment=paper_sim1", f"controller={controller}", "sim.control_period=0.02", *SHORT
    )
    with pytest.raises(ValueError, match=rf"^{setting}: unstable when sampled at "):
        build(slow)


def test_the_rhonn_s_refusal_is_one_line_and_exit_status_2(tmp_path):
    proc = run_script(
        "run.py",
        "experiment=paper_sim1",
        "sim.control_period=0.02",
        *SHORT,
        f"hydra.run.dir={tmp_path / 'run'}",
        cwd=tmp_path,
    )
    assert proc.returncode == 2
    first = proc.stderr.strip().splitlines()[0]
    assert first.startswith("error: controller.observer_gain: unstable when sampled at ")
    assert "spectral radius 3 >= 1" in first and "Traceback" not in proc.stderr
    assert not (tmp_path / "run" / "metrics.json").exists()


def test_the_hgo_fl_s_bandwidth_is_named_when_it_is_the_setting():
    cfg = compose_config(
        "experiment=paper_sim1",
        "controller=hgo_fl",
        "controller.observer_bandwidth=2500",
        *SHORT,
    )
    with pytest.raises(ValueError, match=r"^controller\.observer_bandwidth: unstable"):
        build(cfg)


def test_the_sampled_loop_check_passes_a_slow_observer_and_refuses_a_fast_one():
    # rho = 2, poles at -w: K_o = [2w, w^2], K_c = [25, 10], b0 = 2, dt = 1 ms
    names = dict(observer="o", control="c", nominal="b")
    for w, stable in ((200.0, True), (1500.0, True), (2500.0, False)):
        k_obs = np.array([2 * w, w * w])
        if stable:
            assert check_sampled_loop(k_obs, [25.0, 10.0], 2.0, 1e-3, **names) < 1
        else:
            with pytest.raises(ValueError, match=r"^o: unstable.*lower o \(or c\)"):
                check_sampled_loop(k_obs, [25.0, 10.0], 2.0, 1e-3, **names)


def test_a_nominal_gain_that_overflows_the_control_is_named():
    cfg = compose_config("experiment=paper_sim1", "controller=hgo_fl", "controller.g0=1e-320")
    with pytest.raises(ValueError, match=r"^controller\.g0 = 1e-320: the sampled nominal loop"):
        build(cfg)
