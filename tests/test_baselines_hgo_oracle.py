"""Baselines hgo_fl (fixed nominal model) and computed_torque (the oracle), and the truth.

- hgo_fl's compiled step is the numpy equations, and is the RHONN without learning;
- the truth channel gives the analytic f, g of the arm and the rig;
- the oracle tracks to the bound its sampling leaves;
- bad settings are refused naming the setting.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rhonn_mj.control.hgo_fl import HGOFLConfig, HGOFLController
from rhonn_mj.control.normal_form import brunovsky, control_gain_at, observer_gain_at
from rhonn_mj.control.oracle.computed_torque import (
    ComputedTorqueConfig,
    ComputedTorqueController,
)
from rhonn_mj.control.rhonn.controller import (
    RegressorConfig,
    RHONNController,
    RHONNControllerConfig,
)
from rhonn_mj.plant.mujoco_plant import MujocoPlant
from rhonn_mj.sim.loop import simulate

ROOT = Path(__file__).resolve().parents[1]
ARM = ROOT / "models" / "single_link_arm" / "single_link_arm.xml"
RIG = ROOT / "models" / "heli_yaw_rig" / "heli_yaw_rig.xml"
DT = 1e-3


def _arm(rho: int = 2) -> MujocoPlant:
    return MujocoPlant(
        ARM, actuator="shoulder_torque", sensor="shoulder_angle", relative_degree=rho
    )


def _rig(rho: int = 3, **parameters) -> MujocoPlant:
    return MujocoPlant(
        RIG, actuator="tail_rotor", sensor="yaw_angle", relative_degree=rho, parameters=parameters
    )


def _sine_reference(n: int, rho: int) -> np.ndarray:
    """[y_d, ..., y_d^(rho)] of y_d = sin t at t_k = k dt."""
    t = np.arange(n) * DT
    return np.stack([np.sin(t + i * np.pi / 2) for i in range(rho + 1)], axis=1)


# -- hgo_fl --------------------------------------------------------------------------------


def _hgo_reference_step(xh, y, ref, cfg, rho, u_lim):
    """eq. (25) and (15) with W^T z -> f0, g0 in plain numpy (matrix form), forward Euler."""
    a, b, c = brunovsky(rho)
    ko, kc = np.asarray(cfg.observer_gain), np.asarray(cfg.control_gain)
    u_main = (-cfg.f0 + ref[:, rho] + (ref[:, :rho] - xh) @ kc) / cfg.g0
    u = np.clip(u_main, *u_lim)
    y_err = y - xh @ c
    xdot = xh @ a.T + np.outer(cfg.f0 + cfg.g0 * u, b) + np.outer(y_err, ko)
    return xh + DT * xdot, u, u_main


@pytest.mark.parametrize("rho", [1, 2, 3])
def test_hgo_kernel_equals_numpy_reference(rho):
    rng = np.random.default_rng(rho)
    nsim = 3
    cfg = HGOFLConfig(
        observer_gain=list(observer_gain_at(rho, 80.0)),
        control_gain=list(control_gain_at(rho, 7.0)),
        f0=0.7,
        g0=1.8,
    )
    span = cfg.control_gain[0] / cfg.g0
    u_lim = (-1.2 * span, span)  # some steps saturate, most not
    ctrl = HGOFLController(cfg, relative_degree=rho, dt=DT, u_limits=u_lim, nsim=nsim)
    names = [s.name for s in ctrl.signals]
    xh = rng.normal(size=(nsim, rho))
    ctrl.x_hat[:] = xh
    saturated = 0
    for _ in range(200):
        y = rng.normal(size=nsim)
        ref = rng.normal(size=(nsim, rho + 1))
        x_before = xh.copy()
        xh, u, u_main = _hgo_reference_step(xh, y, ref, cfg, rho, u_lim)
        out = ctrl.step(0.0, y, ref)
        np.testing.assert_allclose(out, u, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(ctrl.x_hat, xh, rtol=1e-12, atol=1e-12)
        o = ctrl.outputs
        np.testing.assert_allclose(o[:, names.index("u_main")], u_main, rtol=1e-12)
        np.testing.assert_array_equal(o[:, names.index("saturated")], (u != u_main) * 1.0)
        for j in range(rho):  # the estimate at the sampling instant, before the update
            np.testing.assert_array_equal(o[:, names.index(f"x{j + 1}_hat")], x_before[:, j])
        np.testing.assert_array_equal(o[:, names.index("f_hat")], 0.7)
        np.testing.assert_array_equal(o[:, names.index("g_hat")], 1.8)
        saturated += int(np.sum(u != u_main))
    assert 0 < saturated < 200 * nsim  # both branches of the limit ran
    # One reference row for every simulation (a (rho + 1,) reference) broadcasts.
    y, ref = rng.normal(size=nsim), rng.normal(size=rho + 1)
    xh, u, _ = _hgo_reference_step(xh, y, np.tile(ref, (nsim, 1)), cfg, rho, u_lim)
    np.testing.assert_allclose(ctrl.step(0.0, y, ref), u, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("rho", [2, 3])
def test_hgo_fl_is_the_rhonn_without_learning(rho):
    """RHONN with a bias-only regressor (z = [1]), gamma = kappa = 0, g_init = g0, f0 = 0.

    Both controllers see the same y from one closed loop (an arm-like chain driven by
    the RHONN's u, with a disturbance, saturating at the start) and must give the
    same u and x_hat at every step.
    """
    k_obs = list(observer_gain_at(rho, 200.0))
    k_ctrl = list(control_gain_at(rho, 20.0))
    rhonn_cfg = RHONNControllerConfig(
        observer_gain=k_obs,
        control_gain=k_ctrl,
        gamma1=0.0,
        gamma2=0.0,
        kappa1=0.0,
        kappa2=0.0,
        g_init=2.0,
        rhonn=RegressorConfig(alpha=2.0, beta=2.0, eps=-1.0, terms=[[0] * rho]),
    )
    hgo_cfg = HGOFLConfig(observer_gain=k_obs, control_gain=k_ctrl, f0=0.0, g0=2.0)
    lim = (-15.0, 15.0)  # the start (y_d' = 1, x_hat = 0) saturates
    rhonn = RHONNController(rhonn_cfg, relative_degree=rho, dt=DT, u_limits=lim)
    hgo = HGOFLController(hgo_cfg, relative_degree=rho, dt=DT, u_limits=lim)
    x = np.zeros(rho)
    n = 400
    ref = _sine_reference(n, rho)
    us = np.empty((n, 2))
    for k in range(n):
        u = float(rhonn.step(k * DT, x[0], ref[k])[0])
        us[k] = u, float(hgo.step(k * DT, x[0], ref[k])[0])
        np.testing.assert_allclose(hgo.x_hat, rhonn.x_hat, rtol=1e-12, atol=1e-15)
        d = 4.0 * np.sin(10 * k * DT)
        x = x + DT * np.append(x[1:], -9.8 * np.sin(x[0]) + 2.0 * (u + d))
    np.testing.assert_allclose(us[:, 1], us[:, 0], rtol=1e-12, atol=1e-12)
    assert np.any(np.abs(us[:, 0]) == 15.0) and np.ptp(us[:, 0]) > 1.0  # not a trivial run


def test_hgo_fl_signals_and_nonfinite_output():
    ctrl = HGOFLController(HGOFLConfig(), relative_degree=2, dt=DT, u_limits=(-30.0, 30.0))
    names = [s.name for s in ctrl.signals]
    assert names == ["u", "saturated", "u_main", "x1_hat", "x2_hat", "f_hat", "g_hat"]
    assert [s.estimates for s in ctrl.signals][3:] == ["x1", "x2", "f", "g"]
    with pytest.raises(FloatingPointError):
        ctrl.step(0.0, np.nan, np.zeros(3))


# -- truth channel -------------------------------------------------------------------------


def test_truth_on_the_arm_is_the_analytic_normal_form():
    """x2' = -9.8 sin x1 + 2 (u + d), at random states, controls (at the limits too) and d."""
    plant = _arm()
    rng = np.random.default_rng(0)
    n = 50
    dist = rng.uniform(-5.0, 5.0, n)
    truth = plant.truth_channel(dist)
    for k in range(n):
        q, v = rng.uniform(-np.pi, np.pi), rng.uniform(-5.0, 5.0)
        plant.data.qpos[0], plant.data.qvel[0] = q, v
        plant.data.ctrl[0] = [-30.0, 30.0, rng.uniform(-30.0, 30.0)][k % 3]  # the last u
        x, f, g = truth.normal_form(k * DT)
        np.testing.assert_allclose(x, [q, v], rtol=0, atol=1e-15)
        assert abs(g - 2.0) < 1e-6
        assert abs(f - (-9.8 * np.sin(q) + 2.0 * dist[k])) < 1e-6


@pytest.mark.parametrize(
    ("inertia", "damping", "lag"), [(0.1, 0.1, 0.10), (0.2, 0.2, 0.15), (0.4, 0.4, 0.25)]
)
def test_truth_on_the_rig_is_the_analytic_normal_form(inertia, damping, lag):
    """g = L/(J tau) (models/heli_yaw_rig/README.md, L = 0.75 m) at any state, stiction
    included; f = -(c/J) psi'' - L T/(J tau) + d'/J while sliding, psi'' with friction."""
    plant = _rig(yaw_inertia=inertia, yaw_damping=damping, tail_lag=lag)
    arm_l, fric = 0.75, 0.02
    g_true = arm_l / (inertia * lag)
    rng = np.random.default_rng(1)
    n = 60
    dist = rng.uniform(-2.0, 2.0, n + 1)
    truth = plant.truth_channel(dist)
    d = plant.data
    for k in range(n):
        t = k * DT
        if k % 2:  # sliding
            v = rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 5.0)
            thrust = rng.uniform(-10.0, 10.0)
        else:  # at rest, net torque below the friction: the soft constraint sticks
            v = 0.0
            thrust = (-dist[k] + rng.uniform(-0.5, 0.5) * fric) / arm_l
        d.qpos[0], d.qvel[0], d.act[0] = rng.uniform(-3.0, 3.0), v, thrust
        d.ctrl[0] = rng.uniform(-10.0, 10.0)
        x, f, g = truth.normal_form(t)
        assert abs(g / g_true - 1.0) < 1e-4, (k, g, g_true)
        if k % 2:
            acc = (arm_l * thrust - damping * v - fric * np.sign(v) + dist[k]) / inertia
            np.testing.assert_allclose(x, [d.qpos[0], v, acc], rtol=1e-9, atol=1e-9)
            d_rate = (dist[k + 1] - dist[k]) / DT
            f_true = -(damping / inertia) * acc - g_true * thrust + d_rate / inertia
            assert abs(f - f_true) < 1e-4 * max(1.0, abs(f_true)), (k, f, f_true)


# -- the oracle ----------------------------------------------------------------------------


def test_oracle_tracks_sine_on_the_arm_to_the_sampling_bound():
    """y_d = sin t under d = 4 sin 10t, 2 s.

    The oracle cancels f, g and the held d exactly at every sample, and on the arm
    (one physics step per control period) MuJoCo's Euler step is exactly
    ``v+ = v + h (f + g u)``, ``q+ = q + h v+``; what is left is that semi-implicit step
    against the reference: ``h^2/2 y_d''`` per step, i.e. a rate error ``h/2 y_d''``
    that the error loop (e1' = e2 + w, e2' = -K_c e) holds at
    ``e1 = (h/2) |y_d''| K_c[1]/K_c[0] <= 0.0005 * 100/2500 = 2e-5 rad``. After 0.5 s
    the start transient (poles -50, double) is below 1e-9; the bound is 2.1e-5.
    """
    plant = _arm()
    n = 2000
    ref = _sine_reference(n, 2)
    dist = 4.0 * np.sin(10.0 * np.arange(n) * DT)
    ctrl = ComputedTorqueController(
        ComputedTorqueConfig(),
        relative_degree=2,
        dt=DT,
        u_limits=plant.ctrl_range,
        truth=plant.truth_channel(dist),
    )
    res = simulate(plant, ctrl, reference=ref, disturbance=dist, truth=False)
    assert res.status == "ok"
    err = np.abs(res.reference[:, 0] - res.y)[res.time >= 0.5]
    assert err.max() < 2.1e-5
    assert err.max() > 1e-6  # the sampling bound is real: the test can tell it apart
    names = [s.name for s in ctrl.signals]
    np.testing.assert_allclose(res.outputs[:, names.index("g_hat")], 2.0, atol=1e-9)
    assert names == ["u", "saturated", "u_main", "x1_hat", "x2_hat", "f_hat", "g_hat"]


def test_oracle_ignores_y():
    plant = _arm()
    truth = plant.truth_channel(np.zeros(4))
    ctrl = ComputedTorqueController(
        ComputedTorqueConfig(), relative_degree=2, dt=DT, u_limits=(-30, 30), truth=truth
    )
    plant.data.qpos[0] = 0.3
    ref = np.array([0.29, 0.0, 0.0])
    u0 = float(ctrl.step(0.0, 0.3, ref)[0])
    assert float(ctrl.step(0.0, 123.0, ref)[0]) == u0
    assert u0 == pytest.approx((9.8 * np.sin(0.3) + 2500 * (0.29 - 0.3)) / 2.0, rel=1e-9)


# -- bad input -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("changes", "setting"),
    [
        (dict(observer_gain=[-400.0, 4e4]), "controller.observer_gain"),
        (dict(observer_gain=[400.0, np.nan]), "controller.observer_gain"),
        (dict(observer_gain=[400.0]), "controller.observer_gain"),
        (dict(control_gain=[2500.0, -100.0]), "controller.control_gain"),
        (dict(g0=0.0), "controller.g0"),
        (dict(g0=-2.0), "controller.g0"),
        (dict(g0=np.nan), "controller.g0"),
        (dict(g0=np.inf), "controller.g0"),
        (dict(f0=np.nan), "controller.f0"),
        (dict(u_min=5.0, u_max=1.0), "controller.u_min"),
    ],
)
def test_hgo_fl_refuses_bad_settings(changes, setting):
    with pytest.raises(ValueError, match=setting.replace(".", r"\.")):
        HGOFLController(HGOFLConfig(**changes), relative_degree=2, dt=DT)


@pytest.mark.parametrize(
    "gain", [[2500.0, -100.0], [-2500.0, 100.0], [2500.0, np.nan], [1.0, 2.0, 3.0]]
)
def test_oracle_refuses_bad_gain(gain):
    plant = _arm()
    with pytest.raises(ValueError, match=r"controller\.control_gain"):
        ComputedTorqueController(
            ComputedTorqueConfig(control_gain=gain),
            relative_degree=2,
            dt=DT,
            truth=plant.truth_channel(np.zeros(3)),
        )


def test_oracle_refuses_nsim_above_one():
    plant = _arm()
    with pytest.raises(ValueError, match="nsim"):
        ComputedTorqueController(
            ComputedTorqueConfig(),
            relative_degree=2,
            dt=DT,
            nsim=2,
            truth=plant.truth_channel(np.zeros(3)),
        )


def test_truth_refuses_plants_without_a_normal_form():
    # The rig with its lag ignored: the actuator has dynamics, so no rho = 2 f, g.
    with pytest.raises(ValueError, match=r"relative degree is 3.*plant\.relative_degree=3"):
        _rig(rho=2).truth_channel(np.zeros(3))
    # The arm's motor has no lag: no rho = 3 chain.
    with pytest.raises(ValueError, match=r"first-order \(dyntype filter\) actuator"):
        _arm(rho=3).truth_channel(np.zeros(3))
    with pytest.raises(ValueError, match="relative_degree 2 or 3"):
        _arm(rho=1).truth_channel(np.zeros(3))


def test_oracle_refuses_a_truth_of_another_relative_degree():
    with pytest.raises(ValueError, match="truth channel is of relative degree 3"):
        ComputedTorqueController(
            ComputedTorqueConfig(),
            relative_degree=2,
            dt=DT,
            truth=_rig().truth_channel(np.zeros(3)),
        )


# -- presets -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("preset", "cls", "expected"),
    [
        ("hgo_fl", HGOFLConfig, HGOFLConfig()),
        (
            "heli_hgo_fl",
            HGOFLConfig,
            HGOFLConfig(
                observer_gain=list(observer_gain_at(3, 130.0)),
                control_gain=list(control_gain_at(3, 10.0)),
                g0=40.0,
            ),
        ),
        ("computed_torque", ComputedTorqueConfig, ComputedTorqueConfig()),
        (
            "heli_computed_torque",
            ComputedTorqueConfig,
            ComputedTorqueConfig(control_gain=list(control_gain_at(3, 10.0))),
        ),
    ],
)
def test_presets_compose_to_the_tuned_values(preset, cls, expected):
    from hydra import compose, initialize_config_dir
    from hydra.core.config_store import ConfigStore
    from omegaconf import OmegaConf

    from rhonn_mj.config import register_configs

    register_configs()
    store = ConfigStore.instance()
    for schema in (HGOFLConfig, ComputedTorqueConfig):  # idempotent once the registry has them
        store.store(group="controller", name=f"{schema().kind}_schema", node=schema)
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        cfg = compose("config", overrides=[f"controller={preset}"])
    got = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(cls), cfg.controller))
    assert got == expected


@pytest.mark.parametrize("config_cls", [RHONNControllerConfig, HGOFLConfig])
def test_bandwidth_settings_place_every_pole(config_cls):
    """observer_bandwidth / controller_bandwidth give the gains of (s + w)^rho (the
    designs of heli_hgo_fl's gains), win over the gain vectors, and refuse w <= 0 by name."""
    cls = RHONNController if config_cls is RHONNControllerConfig else HGOFLController
    cfg = config_cls(observer_bandwidth=130.0, controller_bandwidth=10.0)
    c = cls(cfg, relative_degree=3, dt=DT, u_limits=(-10.0, 10.0))
    np.testing.assert_allclose(c.k_obs, [390.0, 50700.0, 2197000.0])  # 3w, 3w^2, w^3
    np.testing.assert_allclose(c.k_ctrl, [1000.0, 300.0, 30.0])  # wc^3, 3wc^2, 3wc
    for name in ("observer_bandwidth", "controller_bandwidth"):
        with pytest.raises(ValueError, match=f"controller.{name} must be a finite number > 0"):
            cls(config_cls(**{name: -1.0}), relative_degree=2, dt=DT, u_limits=(-1.0, 1.0))
