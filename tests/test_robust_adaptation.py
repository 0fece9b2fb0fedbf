"""The robust modifications of the adaptive law (controller.robust) and the rig preset
heli_rhonn: each modification in the compiled step equals the plain-numpy reference,
the dead zone freezes, the projection bounds, bad settings are named, the preset runs.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import compose_config

from rhonn_mj.control.rhonn.controller import (
    RegressorConfig,
    RHONNController,
    RHONNControllerConfig,
    RobustConfig,
    SupervisorConfig,
    reference_step,
)
from rhonn_mj.runners.experiment import run

DT = 1e-3


def _controller(robust: RobustConfig, *, rho: int = 3, nsim: int = 2, **kwargs) -> RHONNController:
    """A rho = 3 controller with every part on (supervisor included) and ``robust``."""
    gains = {
        2: ([400.0, 4.0e4], [2500.0, 100.0]),
        3: ([520.0, 101400.0, 8788000.0], [1000.0, 300.0, 30.0]),
    }[rho]
    cfg = RHONNControllerConfig(
        observer_gain=gains[0],
        control_gain=gains[1],
        gamma1=1.0e4,
        gamma2=1.0e3,
        kappa1=1.0e-3,
        kappa2=2.0e-3,
        g_min=0.5,
        g_init=2.0,
        rhonn=RegressorConfig(alpha=0.4, beta=2.0, eps=-0.2),
        supervisor=SupervisorConfig(enabled=True, a=0.01, m_e=0.05, boundary_layer=0.5),
        robust=robust,
        **kwargs,
    )
    return RHONNController(cfg, relative_degree=rho, dt=DT, u_limits=(-10.0, 10.0), nsim=nsim)


def _randomize(ctrl: RHONNController, rng: np.random.Generator) -> None:
    ctrl._state[:] = 0.05 * rng.normal(size=ctrl._state.shape)
    ctrl.w1[:] = rng.normal(size=ctrl.w1.shape)
    ctrl.w2[:] = 1.0 + 0.2 * rng.normal(size=ctrl.w2.shape)


MODIFICATIONS = {
    "none": RobustConfig(),
    "dead_zone": RobustConfig(dead_zone=1e-4),
    "dead_zone_exempt_bias": RobustConfig(dead_zone=1e-4, exempt_bias=True),
    "projection_ball": RobustConfig(projection_w1=1.5, projection_w2=2.5),
    "projection_smooth": RobustConfig(
        projection="smooth", projection_w1=1.5, projection_w2=2.5, projection_tolerance=0.2
    ),
    "normalization": RobustConfig(normalization=0.7),
    "regressor_filter": RobustConfig(regressor_filter=40.0),
    "regressor_states": RobustConfig(regressor_states=1),
    "e_modification": RobustConfig(e_mod1=2.0, e_mod2=3.0),
    "all": RobustConfig(
        dead_zone=1e-4,
        exempt_bias=True,
        projection="smooth",
        projection_w1=2.0,
        projection_w2=3.0,
        normalization=0.3,
        regressor_filter=40.0,
        regressor_states=2,
        e_mod1=1.0,
        e_mod2=1.0,
    ),
}


@pytest.mark.parametrize("name", list(MODIFICATIONS))
def test_compiled_step_equals_the_numpy_reference(name):
    """300 random steps of two simulations (a fresh random state every 15 steps, so
    that the open loop stays in range): state and every output signal agree."""
    rng = np.random.default_rng(sum(map(ord, name)))
    ctrl = _controller(MODIFICATIONS[name])
    names = [s.name for s in ctrl.signals]
    flags = []
    for k in range(300):
        if k % 15 == 0:
            _randomize(ctrl, rng)
        y = ctrl.x_hat[:, 0] + 1.5e-4 * rng.normal(size=ctrl.nsim)
        ref = np.concatenate([0.03 * rng.normal(size=ctrl.rho), rng.normal(size=1)])
        state, outputs = reference_step(ctrl, y, ref)
        ctrl.step(0.0, y, ref)
        np.testing.assert_allclose(ctrl._state, state, rtol=1e-11, atol=1e-12)
        np.testing.assert_allclose(ctrl.outputs, outputs, rtol=1e-11, atol=1e-12)
        flags.append(ctrl.outputs[:, [names.index("adapting"), names.index("projecting")]])
    adapting, projecting = np.mean(flags, axis=(0, 1))
    rob = MODIFICATIONS[name]
    if rob.dead_zone > 0:  # both sides of the dead zone were compared
        assert 0.1 < adapting < 0.9
    if rob.projection_w1 is not None:  # and both sides of the projection's boundary
        assert 0.01 < projecting < 0.99


@pytest.mark.parametrize("exempt", [False, True])
def test_dead_zone_freezes_the_weights_inside_it(exempt):
    width = 0.01
    ctrl = _controller(RobustConfig(dead_zone=width, exempt_bias=exempt), nsim=1)
    rng = np.random.default_rng(0)
    _randomize(ctrl, rng)
    w1, w2 = ctrl.w1.copy(), ctrl.w2.copy()
    y = ctrl.x_hat[0, 0] + 0.9 * width  # |y - y_hat| <= width
    ctrl.step(0.0, y, np.array([0.0, 0.0, 0.0, 1.0]))
    bias = ctrl.bias_index
    assert bias == 0
    np.testing.assert_array_equal(ctrl.w2, w2)  # W2 frozen: no gradient, no leakage
    np.testing.assert_array_equal(ctrl.w1[:, 1:], w1[:, 1:])
    if exempt:  # the bias weight (the extended state) keeps integrating y~
        assert ctrl.w1[0, bias] != w1[0, bias]
    else:
        np.testing.assert_array_equal(ctrl.w1, w1)
    names = [s.name for s in ctrl.signals]
    assert ctrl.outputs[0, names.index("adapting")] == 0.0
    # Outside the dead zone the law runs on y~ - width sgn(y~).
    w1, w2 = ctrl.w1.copy(), ctrl.w2.copy()
    y = ctrl.x_hat[0, 0] + 3.0 * width
    ctrl.step(0.0, y, np.array([0.0, 0.0, 0.0, 1.0]))
    assert np.all(ctrl.w2 != w2) and np.all(ctrl.w1 != w1)
    assert ctrl.outputs[0, names.index("adapting")] == 1.0


def test_normalization_and_e_modification_change_one_step_as_written():
    """One step of W2 by hand: (z u y~ / m^2 - kappa2 W2 - kappa_e |y~| W2) Gamma2 dt."""
    nu, ke2 = 0.5, 40.0
    ctrl = _controller(RobustConfig(normalization=nu, e_mod2=ke2), nsim=1)
    rng = np.random.default_rng(3)
    _randomize(ctrl, rng)
    x_hat, w2 = ctrl.x_hat[0].copy(), ctrl.w2[0].copy()
    from rhonn_mj.control.rhonn.regressor import regressor

    net = ctrl.config.rhonn
    z = regressor(x_hat, ctrl.exponents, alpha=net.alpha, beta=net.beta, eps=net.eps)
    y = x_hat[0] + 0.02
    ctrl.step(0.0, y, np.array([0.0, 0.0, 0.0, 1.0]))
    names = [s.name for s in ctrl.signals]
    u = ctrl.outputs[0, names.index("u")]
    y_err = y - x_hat[0]
    m2 = 1.0 + nu * (z @ z) * (1.0 + u * u)
    cfg = ctrl.config
    expected = w2 + DT * cfg.gamma2 * (z * u * y_err / m2 - cfg.kappa2 * w2 - ke2 * abs(y_err) * w2)
    np.testing.assert_allclose(ctrl.w2[0], expected, rtol=1e-12)


@pytest.mark.parametrize("kind", ["ball", "smooth"])
def test_projection_keeps_every_weight_vector_in_its_ball(kind):
    m1, m2 = 1.5, 2.5
    rng = np.random.default_rng(1)
    free = _controller(RobustConfig(), nsim=1)
    bounded = _controller(RobustConfig(projection=kind, projection_w1=m1, projection_w2=m2), nsim=1)
    grew = 0.0
    for ctrl in (free, bounded):
        ctrl.w1[:] = 0.0
        ctrl.w2[:] = 1.0 / np.sqrt(ctrl.n_terms)  # |W2| = 1, inside the ball
    for _ in range(2000):  # large, persistent output errors drive the weights outwards
        y = 0.5 + 0.1 * rng.normal()
        ref = np.array([0.0, 0.0, 0.0, 5.0])
        for ctrl in (free, bounded):
            ctrl.step(0.0, y, ref)
        assert np.linalg.norm(bounded.w1) <= m1 * (1 + 1e-12)
        assert np.linalg.norm(bounded.w2) <= m2 * (1 + 1e-12)
        grew = max(grew, np.linalg.norm(free.w1) / m1, np.linalg.norm(free.w2) / m2)
    assert grew > 2.0  # without the projection they leave the balls
    names = [s.name for s in bounded.signals]
    assert bounded.outputs[0, names.index("projecting")] == 1.0


@pytest.mark.parametrize(
    ("robust", "kwargs", "match"),
    [
        (RobustConfig(dead_zone=-1e-3), {}, r"controller\.robust\.dead_zone"),
        (RobustConfig(dead_zone=float("nan")), {}, r"controller\.robust\.dead_zone"),
        (RobustConfig(projection_w1=0.0), {}, r"controller\.robust\.projection_w1"),
        (RobustConfig(projection_w2=-2.0), {}, r"controller\.robust\.projection_w2"),
        (
            RobustConfig(projection_w2=10.0),
            {"g_init": 40.0},
            r"controller\.robust\.projection_w2.*g_init",
        ),
        (RobustConfig(projection="sphere"), {}, r"controller\.robust\.projection"),
        (RobustConfig(projection_tolerance=0.0), {}, r"controller\.robust\.projection_tolerance"),
        (RobustConfig(normalization=-1.0), {}, r"controller\.robust\.normalization"),
        (RobustConfig(e_mod1=-1.0), {}, r"controller\.robust\.e_mod1"),
        (RobustConfig(e_mod2=float("inf")), {}, r"controller\.robust\.e_mod2"),
        (RobustConfig(regressor_filter=-5.0), {}, r"controller\.robust\.regressor_filter"),
        (RobustConfig(regressor_filter=5000.0), {}, r"controller\.robust\.regressor_filter"),
        (RobustConfig(regressor_states=0), {}, r"controller\.robust\.regressor_states"),
        (RobustConfig(regressor_states=4), {}, r"controller\.robust\.regressor_states"),
        (
            RobustConfig(),
            {"supervisor": SupervisorConfig(enabled=True, f_upper=-1.0)},
            r"controller\.supervisor\.f_upper",
        ),
        (
            RobustConfig(),
            {"supervisor": SupervisorConfig(enabled=True, g_lower=0.0)},
            r"controller\.supervisor\.g_lower",
        ),
    ],
)
def test_bad_settings_are_named_errors_before_the_first_step(robust, kwargs, match):
    cfg = RHONNControllerConfig(
        observer_gain=[520.0, 101400.0, 8788000.0],
        control_gain=[1000.0, 300.0, 30.0],
        robust=robust,
        **kwargs,
    )
    with pytest.raises(ValueError, match=match):
        RHONNController(cfg, relative_degree=3, dt=DT, u_limits=(-10.0, 10.0))


def test_bad_robust_setting_of_a_run_fails_before_any_step_naming_it(tmp_path):
    cfg = compose_config(
        "experiment=heli_course",
        "controller=heli_rhonn",
        "controller.robust.projection_w2=20",  # the preset's g_init = 40 lies outside
        "recording=off",
    )
    with pytest.raises(ValueError, match=r"controller\.robust\.projection_w2"):
        run(cfg, out_dir=tmp_path, quiet=True)
    assert not any(tmp_path.iterdir())


def test_the_defaults_are_off():
    """Every modification defaults to off: the arm's presets are the paper's law."""
    rob = RobustConfig()
    assert rob.dead_zone == 0 and rob.normalization == 0 and rob.regressor_filter == 0
    assert rob.projection_w1 is None and rob.projection_w2 is None
    assert rob.e_mod1 == 0 and rob.e_mod2 == 0 and rob.regressor_states is None
    assert not rob.exempt_bias
    assert RHONNControllerConfig().robust == rob


def test_short_heli_course_with_the_full_method_stays_ok(tmp_path):
    cfg = compose_config(
        "experiment=heli_course",
        "controller=heli_rhonn",
        "sensor=encoder",
        "sim.duration=5.0",
        "metrics.t_start=1.0",
        "recording=off",
    )
    assert cfg.controller.gamma2 > 0 and cfg.controller.supervisor.enabled
    assert cfg.controller.rhonn.order == 2 and cfg.controller.rhonn.bias
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "ok"
    assert metrics["rms_tracking_error"] < np.deg2rad(0.3)
    assert metrics["saturation_fraction"] < 0.05
    assert metrics["supervisor_active_fraction"] < 0.05
    traj = np.load(tmp_path / "trajectory.npz")
    assert np.all(np.isfinite(traj["w1_norm"])) and np.all(np.isfinite(traj["g_hat"]))
    assert traj["w2_norm"].max() <= cfg.controller.robust.projection_w2 * (1 + 1e-12)
