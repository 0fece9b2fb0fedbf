"""The dead zone sized from the sensor (controller.robust.dead_zone_margin): the
sensitivity against closed forms and against the controller's own loop, the width the
controller uses against the rule, the presets following the run's sensor group, and
bad settings named before any step."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import compose_config

from rhonn_mj.control.rhonn.controller import (
    RegressorConfig,
    RHONNController,
    RHONNControllerConfig,
    RobustConfig,
    reference_step,
)
from rhonn_mj.control.rhonn.dead_zone import (
    MAX_STEPS,
    output_error_sensitivity,
    sensitivity_norms,
    sensor_dead_zone,
)
from rhonn_mj.runners.experiment import build, run

DT = 1e-3
#: heli_rhonn's observer: (s + 125)^3 (s + 87.5), K_o and the bias weight's Gamma1.
HELI_K_OBS, HELI_GAMMA1 = [462.5, 79687.5, 6054687.5], 1.708984375e8


def test_sensitivity_of_a_one_state_observer_is_the_closed_form():
    """x[k+1] = x + dt l (n - x): h = [1, -dt l, -dt l (1 - dt l), ...], so
    ||h||_1 = 2 and ||h||_2^2 = 1 + (dt l)^2 / (1 - (1 - dt l)^2)."""
    gain = 50.0
    h = output_error_sensitivity([gain], 0.0, DT)
    a = DT * gain
    assert h[0] == pytest.approx(1.0)
    np.testing.assert_allclose(h[1:4], -a * (1 - a) ** np.arange(3))
    l1, l2 = sensitivity_norms([gain], 0.0, DT)
    assert l1 == pytest.approx(2.0, rel=1e-6)
    assert l2**2 == pytest.approx(1 + a * a / (1 - (1 - a) ** 2), rel=1e-6)


def test_a_deadbeat_observer_s_whole_response_is_taken():
    """S(z) = (z - 1)^m / det(zI - A_d); with every pole of A_d at 0 (K_o = [2/dt,
    1/dt^2]), S = (1 - 1/z)^2: h = [1, -2, 1], all of it."""
    h = output_error_sensitivity([2 / DT, 1 / DT**2], 0.0, DT)
    np.testing.assert_allclose(h, [1.0, -2.0, 1.0], atol=1e-9)


def test_a_slow_bias_pole_is_summed_over_a_bounded_horizon():
    """A bias gain of 1e3 puts a pole within 1e-5 of z = 1: the response is capped at
    MAX_STEPS samples, and the slow mode, which nearly cancels against S's zero at
    z = 1, changes the l1 norm of the fast observer by little."""
    k_obs = [375.0, 46875.0, 1953125.0]  # (s + 125)^3
    h = output_error_sensitivity(k_obs, 1.0e3, DT)
    assert len(h) <= MAX_STEPS and np.all(np.isfinite(h))
    assert np.abs(h).sum() == pytest.approx(sensitivity_norms(k_obs, 0.0, DT)[0], rel=0.02)


def test_the_sensitivity_is_the_controller_s_own_response_to_a_measurement_error():
    """Drive the real controller (its compiled step) in closed loop with a chain plant
    y''' = g u integrated as its observer is (forward Euler, g = g_hat), W2 and the
    products frozen by a wide dead zone, the bias weight exempt, no leakage, the rig's
    sigmoid (S(0) = 0, so W2 = [g, 0, ...] and g_hat = g whatever x_hat): the y~ it
    sees after one measurement error n[0] is S's impulse response, bias included."""
    g = 20.0
    cfg = RHONNControllerConfig(
        rhonn=RegressorConfig(alpha=0.2, beta=2.0, eps=-0.1),
        observer_gain=HELI_K_OBS,
        control_gain=[1331.0, 363.0, 33.0],
        gamma1=HELI_GAMMA1,
        kappa1=0.0,
        g_init=g,
        robust=RobustConfig(dead_zone=1.0, exempt_bias=True),
    )
    ctrl = RHONNController(cfg, relative_degree=3, dt=DT)
    a, b = np.diag([1.0, 1.0], 1), np.array([0.0, 0.0, 1.0])
    x, size, steps = np.zeros(3), 1e-4, 200
    y_err = np.zeros(steps)
    for k in range(steps):
        y = x[0] + (size if k == 0 else 0.0)
        y_err[k] = y - ctrl.x_hat[0, 0]
        u = float(np.ravel(ctrl.step(k * DT, y, np.zeros(4)))[0])
        x = x + DT * (a @ x + b * g * u)
    np.testing.assert_array_equal(ctrl.w2[0], np.eye(ctrl.n_terms)[0] * g)  # W2 held
    h = output_error_sensitivity(HELI_K_OBS, HELI_GAMMA1, DT)
    np.testing.assert_allclose(y_err / size, h[:steps], atol=1e-8)
    norms = sensitivity_norms(HELI_K_OBS, HELI_GAMMA1, DT)
    np.testing.assert_allclose(norms, (2.768, 1.189), atol=1e-3)  # the preset's comments


def _controller(robust: RobustConfig) -> RHONNController:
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
    bias_gain = 1.0e7 if exempt else 0.0  # an exempt bias weight is one more observer state
    l1, l2 = sensitivity_norms([300.0, 3.0e4, 1.0e6], bias_gain, DT)
    assert ctrl.dead_zone == pytest.approx(1.1 * (l1 * q / 2 + 4 * l2 * sigma))
    # The compiled step and the numpy reference freeze the weights on the same width.
    names = [sig.name for sig in ctrl.signals]
    ref = np.array([0.0, 0.0, 0.0, 1.0])
    for y_err in (0.99 * ctrl.dead_zone, 1.01 * ctrl.dead_zone):
        ctrl.reset()
        state, outputs = reference_step(ctrl, y_err, ref)
        ctrl.step(0.0, y_err, ref)
        np.testing.assert_allclose(ctrl._state, state, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(ctrl.outputs, outputs, rtol=1e-12, atol=1e-12)
        assert ctrl.outputs[0, names.index("adapting")] == float(y_err > ctrl.dead_zone)


def test_an_ideal_sensor_sizes_the_dead_zone_to_zero():
    assert _controller(RobustConfig(dead_zone_margin=1.1)).dead_zone == 0.0
    assert sensor_dead_zone([5000.0], 0.0, DT, quantization=0, noise_std=0, margin=1) == 0


@pytest.mark.parametrize(
    "robust, match",
    [
        (RobustConfig(dead_zone_margin=0.0), r"controller\.robust\.dead_zone_margin"),
        (RobustConfig(dead_zone_margin=-1.0), r"controller\.robust\.dead_zone_margin"),
        (RobustConfig(dead_zone=1e-3, dead_zone_margin=1.0), r"both set.*margin=null"),
        (RobustConfig(sensor_quantization=-1e-3), r"controller\.robust\.sensor_quantization"),
        (RobustConfig(sensor_noise_std=float("nan")), r"controller\.robust\.sensor_noise_std"),
    ],
)
def test_bad_sizing_settings_are_named(robust, match):
    with pytest.raises(ValueError, match=match):
        _controller(robust)


@pytest.mark.parametrize(
    "override, setting",
    [
        ("controller.observer_bandwidth=3000", "controller.observer_bandwidth"),
        ("controller.observer_gain=[9000,1,1]", "controller.observer_gain"),
    ],
)
def test_an_observer_unstable_at_the_sampling_rate_is_named(override, setting):
    cfg = compose_config(
        "experiment=heli_course", "controller=heli_rhonn", "sensor=encoder", override
    )
    with pytest.raises(ValueError, match=rf"{setting} with controller\.gamma1\) is unstable"):
        build(cfg)


def test_a_margin_without_the_run_s_sensor_figures_is_refused(tmp_path):
    """A preset that sets the margin but not the sensor's figures would size 0."""
    cfg = compose_config(
        "experiment=paper_sim1",
        "sensor=encoder",
        "controller.robust.dead_zone_margin=1.1",
        "recording=off",
    )
    with pytest.raises(ValueError, match=r"dead_zone_margin.*sensor\.quantization"):
        run(cfg, out_dir=tmp_path, quiet=True)
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize(
    "preset, sensor, width",
    [
        ("heli_rhonn", "ideal", 0.0),
        ("heli_rhonn", "encoder", 0.5839e-3),  # the widths the README and the presets quote
        ("heli_rhonn", "cheap", 35.51e-3),
        ("heli_rhonn_noisy", "encoder", 0.5281e-3),
        ("heli_rhonn_noisy", "cheap", 30.98e-3),
    ],
)
def test_the_rig_presets_size_their_dead_zone_from_the_run_s_sensor(preset, sensor, width):
    """The width follows sensor=...; an override of the sensor's figures too."""
    cfg = compose_config("experiment=heli_course", f"controller={preset}", f"sensor={sensor}")
    setup = build(cfg)
    rob, sens = setup.config.controller.robust, setup.config.sensor
    assert (rob.sensor_quantization, rob.sensor_noise_std) == (sens.quantization, sens.noise_std)
    assert setup.controller.dead_zone == pytest.approx(width, rel=2e-4, abs=1e-12)
    noisier = compose_config(
        "experiment=heli_course",
        f"controller={preset}",
        f"sensor={sensor}",
        "sensor.noise_std=0.01",
    )
    assert build(noisier).controller.dead_zone > setup.controller.dead_zone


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
