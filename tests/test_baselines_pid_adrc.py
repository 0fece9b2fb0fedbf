"""The PID and linear ADRC baselines: compiled step against numpy, observer, anti-windup,
bad settings, the Hydra presets and a short closed loop on the arm."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rhonn_mj.control.adrc import ADRCConfig, ADRCController
from rhonn_mj.control.normal_form import control_gain_at, observer_gain_at
from rhonn_mj.control.pid import PIDConfig, PIDController, chain_zoh, pid_gains

CONF_DIR = str(Path(__file__).resolve().parents[1] / "conf")


# ----------------------------------------------------------------------------------------
# Plain-numpy references of the equations in the module docstrings
# ----------------------------------------------------------------------------------------


class _NumpyPID:
    """The PID step of rhonn_mj/control/pid.py, written out in numpy for all rows at once."""

    def __init__(self, kp, ki, kd, kt, n_f, b0, dt, rho, u_lim, feedforward, nsim):
        self.kp, self.ki, self.kd, self.kt, self.dt = kp, ki, kd, kt, dt
        self.a = (2.0 - n_f * dt) / (2.0 + n_f * dt)  # Tustin of N s / (s + N)
        self.b = 2.0 * n_f / (2.0 + n_f * dt)
        self.ff = 1.0 / b0 if feedforward else 0.0
        self.rho_d = min(rho, 2)
        self.u_lim = u_lim
        self.integ = np.zeros(nsim)
        self.y_prev = None
        self.v = np.zeros(nsim)

    def step(self, y, ref):
        if self.y_prev is None:
            self.y_prev = y.copy()
        v = self.a * self.v + self.b * (y - self.y_prev)
        e = ref[:, 0] - y
        terms = np.stack(
            [self.kp * e, self.integ, self.kd * (ref[:, 1] - v), self.ff * ref[:, self.rho_d]], 1
        )
        u_cmd = terms.sum(axis=1)
        u = np.clip(u_cmd, *self.u_lim)
        self.integ = self.integ + self.dt * (self.ki * e + self.kt * (u - u_cmd))
        self.y_prev, self.v = y.copy(), v
        return np.column_stack([u, (u != u_cmd).astype(float), terms])


class _NumpyADRC:
    """The ADRC step of rhonn_mj/control/adrc.py in matrix form, all rows at once."""

    def __init__(self, rho, omega_c, omega_o, b0, dt, u_lim, nsim):
        n = rho + 1
        self.rho, self.b0, self.dt, self.u_lim = rho, b0, dt, u_lim
        self.a = np.eye(n, k=1)
        self.bvec = np.zeros(n)
        self.bvec[rho - 1] = 1.0
        self.l = observer_gain_at(n, omega_o)
        self.k = control_gain_at(rho, omega_c)
        self.z = None
        self.nsim = nsim

    def step(self, y, ref):
        rho = self.rho
        if self.z is None:
            self.z = np.zeros((self.nsim, rho + 1))
            self.z[:, 0] = y
        z = self.z
        out_z = z.copy()
        u_cmd = (ref[:, rho] + (ref[:, :rho] - z[:, :rho]) @ self.k - z[:, rho]) / self.b0
        u = np.clip(u_cmd, *self.u_lim)
        err = y - z[:, 0]
        zdot = z @ self.a.T + np.outer(self.b0 * u, self.bvec) + np.outer(err, self.l)
        self.z = z + self.dt * zdot
        return np.column_stack([u, (u != u_cmd).astype(float), out_z])


def _random_run(ctrl, ref_model, rho, nsim, steps, rng, *, y_step, ref_scale):
    """Drive both with the same random outputs (a random walk, steps of std ``y_step``)
    and random references; compare every output, every step. Returns the fraction of
    saturated row-steps."""
    sat = 0.0
    y = rng.normal(scale=ref_scale, size=nsim)
    for k in range(steps):
        y = y + rng.normal(scale=y_step, size=nsim)
        ref = rng.normal(scale=ref_scale, size=(nsim, rho + 1))
        got = ctrl.step(k * ctrl.dt, y, ref)
        np.testing.assert_array_equal(got, ctrl.outputs[:, 0])
        want = ref_model.step(y, ref)
        np.testing.assert_allclose(ctrl.outputs, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
        sat += ctrl.outputs[:, 1].sum()
    return sat / (steps * nsim)


# Random drive: outputs a random walk, references white; input limits per relative degree
# so that the control is saturated on some steps and not on others (measured 15-85 %).
Y_STEP, REF = 0.003, 0.1
PID_LIMITS = {1: (-0.3, 0.4), 2: (-4.0, 6.0), 3: (-4.0, 6.0)}
ADRC_LIMITS = {1: (-0.3, 0.4), 2: (-2.0, 3.0), 3: (-20.0, 30.0)}


@pytest.mark.parametrize("rho", [1, 2, 3])
@pytest.mark.parametrize("feedforward", [True, False])
def test_pid_step_matches_numpy(rho, feedforward):
    rng = np.random.default_rng(rho)
    dt, b0, omega, n_f, u_lim = 1e-3, 1.5, 4.0, 60.0, PID_LIMITS[rho]
    cfg = PIDConfig(bandwidth=omega, b0=b0, derivative_filter=n_f, feedforward=feedforward)
    ctrl = PIDController(cfg, relative_degree=rho, dt=dt, u_limits=u_lim, nsim=3)
    kp, ki, kd = pid_gains(min(rho, 2), omega, b0)
    assert (ctrl.kp, ctrl.ki, ctrl.kd) == (kp, ki, kd)
    kt = np.sqrt(ki / kd) if kd > 0 else ki / kp  # the rule, T_t = sqrt(T_i T_d) (T_i for PI)
    assert ctrl.kt == pytest.approx(kt, rel=1e-15)
    ref_model = _NumpyPID(kp, ki, kd, kt, n_f, b0, dt, rho, u_lim, feedforward, 3)
    sat = _random_run(ctrl, ref_model, rho, 3, 300, rng, y_step=Y_STEP, ref_scale=REF)
    assert 0.05 < sat < 0.95  # both sides of the limits exercised
    assert [s.name for s in ctrl.signals] == ["u", "saturated", "u_p", "u_i", "u_d", "u_ff"]
    assert not any(s.estimates for s in ctrl.signals)  # a PID estimates nothing


def test_pid_explicit_gains_and_saturation_exercised():
    """Explicit gains override the rule; the random drive hits and misses the limits."""
    rng = np.random.default_rng(7)
    cfg = PIDConfig(kp=2.0, ki=1.0, kd=3.0, antiwindup=20.0, derivative_filter=100.0, b0=1.0)
    ctrl = PIDController(cfg, relative_degree=2, dt=1e-3, u_limits=(-1.0, 1.0), nsim=3)
    assert (ctrl.kp, ctrl.ki, ctrl.kd, ctrl.kt) == (2.0, 1.0, 3.0, 20.0)
    ref_model = _NumpyPID(2.0, 1.0, 3.0, 20.0, 100.0, 1.0, 1e-3, 2, (-1.0, 1.0), True, 3)
    sat = _random_run(ctrl, ref_model, 2, 3, 300, rng, y_step=0.01, ref_scale=0.4)
    assert 0.05 < sat < 0.95


@pytest.mark.parametrize("rho", [1, 2, 3])
def test_adrc_step_matches_numpy(rho):
    rng = np.random.default_rng(10 + rho)
    dt, u_lim = 1e-3, ADRC_LIMITS[rho]
    cfg = ADRCConfig(controller_bandwidth=3.0, observer_bandwidth=30.0, b0=2.5)
    ctrl = ADRCController(cfg, relative_degree=rho, dt=dt, u_limits=u_lim, nsim=3)
    ref_model = _NumpyADRC(rho, 3.0, 30.0, 2.5, dt, u_lim, 3)
    sat = _random_run(ctrl, ref_model, rho, 3, 300, rng, y_step=Y_STEP, ref_scale=REF)
    assert 0.05 < sat < 0.95  # both sides of the limits exercised
    names = [s.name for s in ctrl.signals]
    assert names == ["u", "saturated", *[f"x{i}_hat" for i in range(1, rho + 1)], "f_hat"]
    assert ctrl.signals[-1].estimates == "f"


def test_shared_reference_row_and_reset():
    """A (rho + 1,) reference drives every row alike; reset restarts from scratch."""
    for cls, cfg in ((PIDController, PIDConfig()), (ADRCController, ADRCConfig())):
        ctrl = cls(cfg, relative_degree=2, dt=1e-3, u_limits=(-30.0, 30.0), nsim=2)
        ref = np.array([0.3, 0.1, -0.2])
        first = [ctrl.step(k * 1e-3, 0.05 * k, ref).copy() for k in range(20)]
        assert np.all(first[-1][0] == first[-1][1])
        ctrl.reset()
        again = [ctrl.step(k * 1e-3, 0.05 * k, ref).copy() for k in range(20)]
        np.testing.assert_array_equal(np.array(first), np.array(again))


# ----------------------------------------------------------------------------------------
# Behaviour
# ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("rho", [1, 2, 3])
def test_eso_converges_to_constant_total_disturbance(rho):
    """Open loop (the input held by limits 1e-9 wide): on y^(rho) = F0 + b0 u, simulated
    exactly, the ESO's last state converges to F0 and the others to y, y', ..."""
    dt, b0, f0, u0 = 1e-3, 2.0, -3.0, 0.3
    cfg = ADRCConfig(controller_bandwidth=10.0, observer_bandwidth=200.0, b0=b0)
    ctrl = ADRCController(cfg, relative_degree=rho, dt=dt, u_limits=(u0, u0 + 1e-9))
    phi, gam = chain_zoh(rho, 1.0, dt)  # exact: x_(k+1) = Phi x_k + Gamma (F0 + b0 u_k)
    x = np.zeros(rho)
    x[0] = 0.1
    zero_ref = np.zeros(rho + 1)
    f_hat = []
    for k in range(400):
        u = float(ctrl.step(k * dt, x[0], zero_ref)[0])
        assert u == pytest.approx(u0, abs=2e-9)
        f_hat.append(ctrl.outputs[0, -1])
        x = phi @ x + gam * (f0 + b0 * u)
    assert abs(f_hat[0]) < 1e-12  # started at zero: the ESO knows no disturbance yet
    assert ctrl.z[0, rho] == pytest.approx(f0, rel=1e-6)
    # the state estimates lag the sampled state by O(dt): one step of the predictor
    np.testing.assert_allclose(ctrl.z[0, :rho], x, rtol=5e-3, atol=1e-3)


def _double_integrator_step(antiwindup):
    dt, b0 = 1e-3, 2.0
    cfg = PIDConfig(bandwidth=5.0, b0=b0, antiwindup=antiwindup, feedforward=False)
    ctrl = PIDController(cfg, relative_degree=2, dt=dt, u_limits=(-0.5, 0.5))
    phi, gam = chain_zoh(2, b0, dt)
    x = np.zeros(2)
    ref = np.array([1.0, 0.0, 0.0])  # a unit step: the control saturates for a while
    integ, y, sat = [], [], []
    for k in range(6000):
        u = float(ctrl.step(k * dt, x[0], ref)[0])
        integ.append(ctrl.integrator[0])
        sat.append(ctrl.outputs[0, 1])
        y.append(x[0])
        x = phi @ x + gam * u
    return np.array(integ), np.array(y), np.array(sat)


def test_pid_antiwindup_bounds_the_integrator():
    integ_aw, y_aw, sat_aw = _double_integrator_step(None)  # the rule, kt = sqrt(ki / kd)
    integ_off, y_off, sat_off = _double_integrator_step(0.0)  # plain integration
    assert sat_aw.mean() > 0.05 and sat_off.mean() > 0.05  # both saturate
    assert np.abs(integ_aw).max() < 0.05 * np.abs(integ_off).max()
    assert np.abs(integ_aw).max() < 20.0  # of the order of the limits (0.5) times ki/kt
    assert y_aw.max() - 1.0 < 0.5 * (y_off.max() - 1.0)  # less overshoot
    assert abs(y_aw[-1] - 1.0) < 1e-3  # and it settles


# ----------------------------------------------------------------------------------------
# Bad settings
# ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("changes", "setting"),
    [
        ({"bandwidth": 0.0}, "controller.bandwidth"),
        ({"bandwidth": -5.0}, "controller.bandwidth"),
        ({"bandwidth": float("nan")}, "controller.bandwidth"),
        ({"bandwidth": float("inf")}, "controller.bandwidth"),
        ({"b0": 0.0}, "controller.b0"),
        ({"b0": -2.0}, "controller.b0"),
        ({"b0": float("nan")}, "controller.b0"),
        ({"derivative_filter": 0.0}, "controller.derivative_filter"),
        ({"kp": -1.0}, "controller.kp"),
        ({"ki": -1.0}, "controller.ki"),
        ({"kd": -0.1}, "controller.kd"),
        ({"kd": float("nan")}, "controller.kd"),
        ({"antiwindup": -1.0}, "controller.antiwindup"),
        ({"antiwindup": 5000.0}, "controller.antiwindup"),  # kt dt >= 2
        ({"bandwidth": 600.0, "derivative_filter": 2400.0}, "controller.bandwidth"),  # sampled
        ({"kp": 0.0}, "controller.bandwidth"),  # the nominal loop is not Hurwitz
    ],
)
def test_pid_bad_settings_name_the_setting(changes, setting):
    with pytest.raises(ValueError, match=setting.replace(".", r"\.")):
        PIDController(PIDConfig(**changes), relative_degree=2, dt=1e-3, u_limits=(-30.0, 30.0))


def test_pid_pd_and_pi_are_accepted():
    """ki = 0 (PD) and the rule's PI for rho = 1 pass the stability checks."""
    pd = PIDController(PIDConfig(ki=0.0), relative_degree=2, dt=1e-3)
    assert pd.kt == 0.0 and len(pd.nominal_poles) == 3  # no integrator, no root at 0
    pi = PIDController(PIDConfig(), relative_degree=1, dt=1e-3)
    assert pi.kd == 0.0
    np.testing.assert_allclose(np.sort(pi.nominal_poles.real), [-200.0, -50.0, -50.0], rtol=1e-6)


@pytest.mark.parametrize(
    ("changes", "setting"),
    [
        ({"controller_bandwidth": 0.0}, "controller.controller_bandwidth"),
        ({"controller_bandwidth": -1.0}, "controller.controller_bandwidth"),
        ({"controller_bandwidth": float("nan")}, "controller.controller_bandwidth"),
        ({"observer_bandwidth": 0.0}, "controller.observer_bandwidth"),
        ({"observer_bandwidth": float("inf")}, "controller.observer_bandwidth"),
        ({"observer_bandwidth": 1000.0}, "controller.observer_bandwidth"),  # Euler, dt = 1 ms
        ({"b0": 0.0}, "controller.b0"),
        ({"b0": -2.0}, "controller.b0"),
        ({"b0": float("nan")}, "controller.b0"),
    ],
)
def test_adrc_bad_settings_name_the_setting(changes, setting):
    with pytest.raises(ValueError, match=setting.replace(".", r"\.")):
        ADRCController(ADRCConfig(**changes), relative_degree=2, dt=1e-3, u_limits=(-30.0, 30.0))


def test_fast_observer_still_fine_at_quarter_period():
    """omega_o dt = 0.25 (and beyond, to 0.5) is inside forward-Euler stability."""
    for rho in (1, 2, 3):
        for wo_dt in (0.25, 0.5):
            cfg = ADRCConfig(controller_bandwidth=wo_dt / 4e-3, observer_bandwidth=wo_dt / 1e-3)
            ctrl = ADRCController(cfg, relative_degree=rho, dt=1e-3)
            assert max(abs(np.linalg.eigvals(ctrl.nominal_discrete_loop()))) < 0.99


# ----------------------------------------------------------------------------------------
# Presets and the closed loop on the MuJoCo arm
# ----------------------------------------------------------------------------------------


def _compose(overrides):
    from hydra import compose, initialize_config_dir
    from hydra.core.config_store import ConfigStore

    from rhonn_mj.config import register_configs

    register_configs()
    store = ConfigStore.instance()  # the schemas, whether or not the registry lists the kinds
    store.store(group="controller", name="pid_schema", node=PIDConfig)
    store.store(group="controller", name="adrc_schema", node=ADRCConfig)
    with initialize_config_dir(config_dir=CONF_DIR, version_base=None):
        return compose("config", overrides=[*overrides, "recording=off"])


@pytest.mark.parametrize(
    ("preset", "cls", "expected"),
    [
        ("pid", PIDController, PIDConfig()),
        ("heli_pid", PIDController, PIDConfig(bandwidth=3.0, b0=5.0, derivative_filter=250.0)),
        ("adrc", ADRCController, ADRCConfig()),
        (
            "heli_adrc",
            ADRCController,
            ADRCConfig(controller_bandwidth=10.0, observer_bandwidth=130.0, b0=40.0),
        ),
    ],
)
def test_presets_compose_to_their_schema(preset, cls, expected):
    from omegaconf import OmegaConf

    cfg = _compose([f"controller={preset}"])
    config = OmegaConf.to_object(cfg.controller)
    assert config == expected
    rho = 3 if preset.startswith("heli") else 2
    cls(config, relative_degree=rho, dt=1e-3, u_limits=(-10.0, 10.0))  # validates


@pytest.mark.parametrize(
    ("cls", "config", "bound"),
    [(PIDController, PIDConfig(), 1e-3), (ADRCController, ADRCConfig(), 1e-3)],
)
def test_closed_loop_on_the_arm(cls, config, bound):
    """paper_sim1_disturbed for 2 s: the arm tracks sin t under d = 4 sin 10t."""
    from rhonn_mj.runners.experiment import build
    from rhonn_mj.sim.metrics import compute_metrics

    cfg = _compose(["experiment=paper_sim1_disturbed", "sim.duration=2", "metrics.t_start=1"])
    setup = build(cfg)  # with the default controller; replaced by the baseline below
    c = setup.config
    setup.controller = cls(
        config,
        relative_degree=c.plant.relative_degree,
        dt=c.sim.control_period,
        u_limits=setup.plant.ctrl_range,
    )
    result = setup.simulate(truth=False)
    m = compute_metrics(result, t_start=c.metrics.t_start, sim_time_s=c.sim.duration)
    assert m["status"] == "ok"
    assert m["rms_tracking_error"] < bound
    assert m["saturation_fraction"] < 0.05
    assert result.controller == cls.kind
