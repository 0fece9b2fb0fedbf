"""The dead zone sized from the sensor (controller.robust.dead_zone_margin): the
sensitivity norms against a closed form, the width the controller uses against the
rule, the preset following the run's sensor group, and bad settings named."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import compose_config

from rhonn_mj.control.rhonn.controller import RHONNController, RobustConfig, reference_step
from rhonn_mj.control.rhonn.dead_zone import output_error_sensitivity, sensor_dead_zone
from rhonn_mj.runners.experiment import build, run

DT = 1e-3


def test_sensitivity_of_a_one_state_observer_is_the_closed_form():
    """x[k+1] = x + dt l (n - x): h = [1, -dt l, -dt l (1 - dt l), ...], so
    ||h||_1 = 2 and ||h||_2^2 = 1 + (dt l)^2 / (1 - (1 - dt l)^2)."""
    gain = 50.0
    h = output_error_sensitivity([gain], 0.0, DT)
    a = DT * gain
    assert h[0] == pytest.approx(1.0)
    np.testing.assert_allclose(h[1:4], -a * (1 - a) ** np.arange(3))
    assert np.abs(h).sum() == pytest.approx(2.0, rel=1e-6)
    assert h @ h == pytest.approx(1 + a * a / (1 - (1 - a) ** 2), rel=1e-6)


def test_the_bias_weight_is_one_more_observer_state():
    """With a bias gain the sensitivity is that of the extended observer [K_o, gain]."""
    ko, gb = [300.0, 3.0e4], 1.0e6
    extended = output_error_sensitivity(ko + [gb], 0.0, DT)
    np.testing.assert_allclose(output_error_sensitivity(ko, gb, DT), extended)
    assert not np.allclose(output_error_sensitivity(ko, 0.0, DT)[:50], extended[:50])


def test_an_observer_unstable_at_the_sampling_rate_is_named():
    with pytest.raises(ValueError, match=r"controller\.observer_gain.*unstable"):
        output_error_sensitivity([3000.0], 0.0, DT)  # 1 - dt l = -2


def _controller(robust: RobustConfig) -> RHONNController:
    from rhonn_mj.control.rhonn.controller import RHONNControllerConfig

    cfg = RHONNControllerConfig(
        observer_gain=[300.0, 3.0e4, 1.0e6],
        control_gain=[1000.0, 300.0, 30.0],
        gamma1=1.0e7,
        g_init=20.0,
        robust=robust,
    )
    return RHONNController(cfg, relative_degree=3, dt=DT, u_limits=(-10.0, 10.0))


@pytest.mark.parametrize("exempt", [False, True])
def test_the_controller_uses_the_rule_s_width(exempt):
    q, sigma = 2 * np.pi / 1024, 0.005
    ctrl = _controller(
        RobustConfig(
            dead_zone_margin=1.1, sensor_quantization=q, sensor_noise_std=sigma, exempt_bias=exempt
        )
    )
    bias_gain = 1.0e7 if exempt else 0.0  # z_0 = 1: the bias term of order-2 products
    h = output_error_sensitivity([300.0, 3.0e4, 1.0e6], bias_gain, DT)
    width = 1.1 * (np.abs(h).sum() * q / 2 + 4 * np.sqrt(h @ h) * sigma)
    assert ctrl.dead_zone == pytest.approx(width)
    assert ctrl.dead_zone == pytest.approx(
        sensor_dead_zone(
            [300.0, 3.0e4, 1.0e6], bias_gain, DT, quantization=q, noise_std=sigma, margin=1.1
        )
    )
    # The compiled step and the numpy reference freeze the weights on the same width.
    names = [sig.name for sig in ctrl.signals]
    ref = np.array([0.0, 0.0, 0.0, 1.0])
    for y_err in (0.99 * width, 1.01 * width):
        ctrl.reset()
        state, outputs = reference_step(ctrl, y_err, ref)
        ctrl.step(0.0, y_err, ref)
        np.testing.assert_allclose(ctrl._state, state, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(ctrl.outputs, outputs, rtol=1e-12, atol=1e-12)
        assert ctrl.outputs[0, names.index("adapting")] == float(y_err > width)


def test_an_ideal_sensor_sizes_the_dead_zone_to_zero():
    assert _controller(RobustConfig(dead_zone_margin=1.1)).dead_zone == 0.0


@pytest.mark.parametrize(
    "robust, match",
    [
        (RobustConfig(dead_zone_margin=0.0), r"controller\.robust\.dead_zone_margin"),
        (RobustConfig(dead_zone_margin=-1.0), r"controller\.robust\.dead_zone_margin"),
        (RobustConfig(dead_zone=1e-3, dead_zone_margin=1.0), r"both set"),
        (RobustConfig(sensor_quantization=-1e-3), r"controller\.robust\.sensor_quantization"),
        (RobustConfig(sensor_noise_std=float("nan")), r"controller\.robust\.sensor_noise_std"),
    ],
)
def test_bad_sizing_settings_are_named(robust, match):
    with pytest.raises(ValueError, match=match):
        _controller(robust)


@pytest.mark.parametrize("sensor", ["ideal", "encoder", "cheap"])
def test_the_rig_preset_sizes_its_dead_zone_from_the_run_s_sensor(sensor):
    """heli_rhonn's dead zone follows sensor=...; an override of the sensor's figures too."""
    cfg = compose_config("experiment=heli_course", "controller=heli_rhonn", f"sensor={sensor}")
    setup = build(cfg)
    rob, sens = setup.config.controller.robust, setup.config.sensor
    assert (rob.sensor_quantization, rob.sensor_noise_std) == (sens.quantization, sens.noise_std)
    ctrl = setup.controller
    bias_gain = setup.config.controller.gamma1  # the bias weight is exempt in the preset
    expected = sensor_dead_zone(
        ctrl.k_obs,
        bias_gain,
        DT,
        quantization=sens.quantization,
        noise_std=sens.noise_std,
        margin=rob.dead_zone_margin,
    )
    assert ctrl.dead_zone == pytest.approx(expected)
    assert (ctrl.dead_zone > 0) == (sensor != "ideal")
    noisier = build(
        compose_config(
            "experiment=heli_course",
            "controller=heli_rhonn",
            f"sensor={sensor}",
            "sensor.noise_std=0.01",
        )
    )
    assert noisier.controller.dead_zone > ctrl.dead_zone


def test_encoder_run_with_the_sized_dead_zone_does_not_adapt_on_quantization(tmp_path):
    """The point of the rule: with the encoder the error the sensor explains never
    leaves the dead zone, so W2 (the g estimate) holds over a short course."""
    cfg = compose_config(
        "experiment=heli_course",
        "controller=heli_rhonn",
        "sensor=encoder",
        "sim.duration=8.0",
        "recording=off",
    )
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "ok"
    traj = np.load(tmp_path / "trajectory.npz")
    assert np.ptp(traj["g_hat"]) == 0.0
    assert metrics["adaptation_active_fraction"] == 0.0
