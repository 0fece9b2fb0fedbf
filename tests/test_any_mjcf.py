"""`plant=mjcf` drives a SISO model the suite has never seen, and rejects non-SISO ones.

The models are small MJCF files in tests/assets/:

- cart.xml: a 1 kg cart on a slider joint with a motor `push` and a sensor `cart_pos`
  (x'' = F - 0.5 x', so f = -0.5 x', g = 1);
- no_actuator.xml: a pendulum with a sensor and no actuator;
- tendon_two_joints.xml: one motor on a fixed tendon spanning two hinges;
- site_two_dofs.xml: a site actuator on a body with two hinges (a gimbal).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from rhonn_mj.config import register_configs
from rhonn_mj.runners.experiment import build, run

ROOT = Path(__file__).resolve().parents[1]
ASSETS = Path(__file__).resolve().parent / "assets"


def _compose(*overrides: str):
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return compose("config", overrides=list(overrides))


def _mjcf(model: str, actuator: str, sensor: str, *extra: str):
    return _compose(
        "experiment=paper_sim1",
        "plant=mjcf",
        f"plant.mjcf={ASSETS / model}",
        f"plant.actuator={actuator}",
        f"plant.sensor={sensor}",
        "recording=off",
        *extra,
    )


def test_a_cart_the_suite_has_never_seen_tracks_a_sine(tmp_path):
    cfg = _mjcf(
        "cart.xml",
        "push",
        "cart_pos",
        "reference.amplitude=0.2",
        "sim.duration=3.0",
        "metrics.t_start=1.5",
        "controller.g_init=1.0",
    )
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "ok"
    assert metrics["control_steps"] == 3000
    assert metrics["rms_tracking_error"] < 0.01  # m, on a 0.2 m sine
    traj = np.load(tmp_path / "trajectory.npz")
    # the true dynamics of the cart: f = -0.5 x', g = 1
    np.testing.assert_allclose(traj["g_true"], 1.0, rtol=1e-9)
    np.testing.assert_allclose(traj["f_true"], -0.5 * traj["x_true"][:, 1], atol=1e-9)


def test_the_disturbance_goes_on_the_joint_the_actuator_moves():
    setup = build(_mjcf("cart.xml", "push", "cart_pos", "sim.duration=0.1", "metrics.t_start=0"))
    plant = setup.plant
    plant.actuate(0.0, 3.0)
    assert plant.data.qfrc_applied[plant.dof] == 3.0


@pytest.mark.parametrize(
    ("actuator", "sensor", "match"),
    [
        ("pusher", "cart_pos", r"plant\.actuator.*'pusher'.*\['push'\]"),
        ("push", "cart_position", r"plant\.sensor.*'cart_position'.*\['cart_pos', 'cart_vel'\]"),
    ],
)
def test_wrong_names_list_the_available_ones(actuator, sensor, match):
    with pytest.raises(ValueError, match=match):
        build(_mjcf("cart.xml", actuator, sensor))


def test_a_model_without_an_actuator_is_rejected():
    with pytest.raises(ValueError, match=r"plant\.actuator.*'hinge_motor'.*\[\]"):
        build(_mjcf("no_actuator.xml", "hinge_motor", "angle"))


@pytest.mark.parametrize(
    ("model", "actuator", "sensor"),
    [
        ("tendon_two_joints.xml", "tendon_motor", "shoulder_angle"),
        ("site_two_dofs.xml", "torquer", "yaw_angle"),
    ],
)
def test_an_actuator_on_more_than_one_dof_is_rejected(model, actuator, sensor):
    with pytest.raises(ValueError, match=rf"plant\.actuator.*'{actuator}'.*moves 2 degrees"):
        build(_mjcf(model, actuator, sensor))


def test_a_missing_model_file_is_named():
    with pytest.raises(ValueError, match=r"plant\.mjcf.*no such file"):
        build(_mjcf("no_such_model.xml", "push", "cart_pos"))
