"""The controller on small known systems, for rho = 1, 2, 3, with nothing but y."""

from __future__ import annotations

import inspect
import subprocess
import sys

import numpy as np
import pytest

from rhonn_mj.control.normal_form import brunovsky
from rhonn_mj.control.rhonn.controller import (
    RegressorConfig,
    RHONNController,
    SupervisorConfig,
)
from rhonn_mj.control.rhonn.controller import (
    RHONNControllerConfig as ControllerConfig,
)
from rhonn_mj.control.rhonn.regressor import regressor
from rhonn_mj.control.rhonn.supervisor import indicator, lyapunov_p1, supervisory_control


def _gains(rho: int, p_obs: float, p_ctrl: float) -> tuple[list[float], list[float]]:
    """Observer and controller gains placing all poles at -p (binomial coefficients)."""
    from math import comb

    k_obs = [comb(rho, i + 1) * p_obs ** (i + 1) for i in range(rho)]
    k_ctrl = [comb(rho, i) * p_ctrl ** (rho - i) for i in range(rho)]
    return k_obs, k_ctrl


def _closed_loop(rho, f, g, *, cfg, duration=20.0, dt=1e-3, sub=10, disturbance=None):
    """Simulate x^(rho) = f(x) + g(x) u with fine Euler steps; controller sees y only."""
    ctrl = RHONNController(cfg, relative_degree=rho, dt=dt, u_limits=(-100.0, 100.0))
    x = np.zeros(rho)
    n = int(duration / dt)
    err = np.empty(n)
    for k in range(n):
        t = k * dt
        ref = np.array([np.sin(t + i * np.pi / 2) for i in range(rho + 1)])
        u = float(ctrl.step(t, x[0], ref)[0])
        err[k] = ref[0] - x[0]
        for j in range(sub):
            tt = t + j * dt / sub
            d = 0.0 if disturbance is None else disturbance(tt)
            xdot = np.append(x[1:], f(x) + g(x) * (u + d))
            x = x + dt / sub * xdot
    return err, ctrl


@pytest.mark.parametrize(
    ("rho", "f", "g", "p_obs", "p_ctrl", "gamma2", "bound"),
    [
        (1, lambda x: -2.0 * np.sin(x[0]), lambda x: 1.5, 200.0, 20.0, 100.0, 2e-3),
        (2, lambda x: -9.8 * np.sin(x[0]), lambda x: 2.0, 200.0, 50.0, 100.0, 3e-3),
        (3, lambda x: -8.0 * np.sin(x[0]) - 2.0 * x[1], lambda x: 2.0, 100.0, 10.0, 1e3, 5e-3),
    ],
)
def test_tracks_sine_on_known_system(rho, f, g, p_obs, p_ctrl, gamma2, bound):
    k_obs, k_ctrl = _gains(rho, p_obs, p_ctrl)
    cfg = ControllerConfig(observer_gain=k_obs, control_gain=k_ctrl, gamma2=gamma2, g_init=1.0)
    err, ctrl = _closed_loop(rho, f, g, cfg=cfg, duration=15.0)
    late = err[int(5.0 / 1e-3) :]
    rms = float(np.sqrt(np.mean(late**2)))
    assert np.all(np.isfinite(err))
    assert rms < bound, f"rho={rho}: rms tracking error {rms:.4g} >= {bound}"
    # Adaptation matters: the same loop with frozen weights (pure guess f=0, g=g_init)
    # tracks worse.
    frozen = ControllerConfig(
        observer_gain=k_obs, control_gain=k_ctrl, gamma1=0.0, gamma2=0.0, g_init=1.0
    )
    err0, _ = _closed_loop(rho, f, g, cfg=frozen, duration=15.0)
    rms0 = float(np.sqrt(np.mean(err0[int(5.0 / 1e-3) :] ** 2)))
    assert rms0 > 1.3 * rms


def test_step_matches_the_numpy_equations():
    """One compiled step equals eq. (9)-(11), (15), (17), (25), (37), (38) in numpy."""
    rho = 2
    sup = SupervisorConfig(enabled=True, m_e=0.05, a=0.01, boundary_layer=0.02, norm="full")
    cfg = ControllerConfig(
        observer_gain=[400.0, 4e4],
        control_gain=[2500.0, 100.0],
        rhonn=RegressorConfig(alpha=2.0, beta=2.0, eps=-1.0),
        supervisor=sup,
    )
    ctrl = RHONNController(cfg, relative_degree=rho, dt=1e-3)
    rng = np.random.default_rng(1)
    ctrl.x_hat[:] = [0.1, -0.2]
    ctrl.w1[:] = rng.normal(size=ctrl.n_terms)
    ctrl.w2[:] = 0.5 + 0.1 * rng.normal(size=ctrl.n_terms)
    x_hat, w1, w2 = ctrl.x_hat[0].copy(), ctrl.w1[0].copy(), ctrl.w2[0].copy()
    y, ref = 0.13, np.array([0.15, 0.9, -0.1])

    u = float(ctrl.step(0.0, y, ref)[0])

    z = regressor(x_hat, ctrl.exponents, alpha=2.0, beta=2.0, eps=-1.0)
    f_hat, g_hat = w1 @ z, w2 @ z
    assert g_hat > cfg.g_min
    u_main = (-f_hat + ref[2] + ctrl.k_ctrl @ (ref[:2] - x_hat)) / g_hat
    # The supervisor's e: y itself, then the model-free linear observer xi (at 0 before
    # this step; it advances with y after e is formed, like x_hat).
    xi_next = np.array([1e-3 * ctrl.k_obs[0] * y, 1e-3 * ctrl.k_obs[1] * y])
    np.testing.assert_allclose(ctrl.x_supervisor[0], xi_next, rtol=1e-12)
    e = np.array([ref[0] - y, ref[1] - 0.0])
    i_star = indicator(np.linalg.norm(e), sup.a, sup.m_e)
    p1 = lyapunov_p1(ctrl.k_ctrl, [ctrl.k_ctrl[0], 1.0])
    u_s = supervisory_control(
        e,
        u_main,
        ref[2],
        p1=p1,
        k_ctrl=ctrl.k_ctrl,
        f_upper=sup.f_upper,
        g_lower=sup.g_lower,
        boundary_layer=sup.boundary_layer,
    )
    out = dict(zip([s.name for s in ctrl.signals], ctrl.outputs[0], strict=True))
    np.testing.assert_array_equal(
        [out["x1_hat"], out["x2_hat"]], x_hat
    )  # the estimate at the sampling instant, before this step's update
    np.testing.assert_allclose(
        [out["u_main"], out["indicator"], out["u_supervisor"], u],
        [u_main, i_star, i_star * u_s, u_main + i_star * u_s],
        rtol=1e-12,
    )
    a, b, c = brunovsky(rho)
    y_err = y - c @ x_hat
    x_next = x_hat + 1e-3 * (a @ x_hat + b * (f_hat + g_hat * u) + ctrl.k_obs * y_err)
    np.testing.assert_allclose(ctrl.x_hat[0], x_next, rtol=1e-12)
    np.testing.assert_allclose(ctrl.w1[0], w1 + 1e-3 * 1e4 * (z * y_err - cfg.kappa1 * w1))
    np.testing.assert_allclose(
        ctrl.w2[0], w2 + 1e-3 * cfg.gamma2 * (z * u * y_err - cfg.kappa2 * w2)
    )


def test_guard_keeps_g_hat_above_g_min():
    cfg = ControllerConfig(g_min=0.5)
    ctrl = RHONNController(cfg, relative_degree=2, dt=1e-3)
    ctrl.w2[:] = -1.0  # W2^T z < 0: the division of eq. (25) would flip the sign
    ctrl.step(0.0, 0.0, np.zeros(3))
    names = [s.name for s in ctrl.signals]
    assert ctrl.outputs[0, names.index("g_hat")] == pytest.approx(0.5)


def test_state_has_a_leading_simulation_axis():
    """Four plants in lockstep give four independent, correct steps."""
    cfg = ControllerConfig()
    batch = RHONNController(cfg, relative_degree=2, dt=1e-3, nsim=4)
    ys = np.array([0.0, 0.1, -0.2, 0.3])
    u_batch = batch.step(0.0, ys, np.array([0.0, 1.0, 0.0])).copy()
    for i, y in enumerate(ys):
        single = RHONNController(cfg, relative_degree=2, dt=1e-3)
        assert single.step(0.0, y, np.array([0.0, 1.0, 0.0]))[0] == u_batch[i]
    assert batch.x_hat.shape == (4, 2) and batch.w1.shape == (4, batch.n_terms)


def test_controller_sees_time_output_reference_only_and_never_imports_mujoco():
    params = list(inspect.signature(RHONNController.step).parameters)
    assert params == ["self", "t", "y", "reference"]
    code = (
        "import sys, rhonn_mj.control.rhonn.controller, rhonn_mj.sim.loop, "
        "rhonn_mj.signals.references, rhonn_mj.signals.disturbances; "
        "print('mujoco' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize(
    ("kwargs", "rho", "match"),
    [
        ({"observer_gain": [-1.0, 5.0]}, 2, r"controller.observer_gain.*eigenvalues"),
        ({"control_gain": [400.0, -40.0]}, 2, r"controller.control_gain.*eigenvalues"),
        ({"control_gain": [1.0]}, 2, r"controller.control_gain must be a list of 2"),
        ({"gamma1": -1.0}, 2, r"controller.gamma1"),
        ({"kappa2": -1e-3}, 2, r"controller.kappa2"),
        ({"g_min": 0.0}, 2, r"controller.g_min"),
        ({}, 0, r"relative_degree must be >= 1"),
        (
            {"supervisor": SupervisorConfig(enabled=True, a=0.1, m_e=0.05)},
            2,
            r"controller.supervisor.a",
        ),
    ],
)
def test_bad_settings_are_named(kwargs, rho, match):
    with pytest.raises(ValueError, match=match):
        RHONNController(ControllerConfig(**kwargs), relative_degree=rho, dt=1e-3)


def test_nonfinite_state_raises():
    ctrl = RHONNController(ControllerConfig(), relative_degree=2, dt=1e-3)
    with pytest.raises(FloatingPointError, match="non-finite"):
        ctrl.step(0.0, np.nan, np.zeros(3))
