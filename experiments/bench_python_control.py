"""The same closed loop written with python-control, timed against the suite's loop.

    pip install -e ".[bench]" && python experiments/bench_python_control.py [repeats=3]

The baseline is what a control researcher would write first: the whole sampled-data
loop of ``paper_sim2`` (the arm ``x2' = -9.8 sin x1 + 2 (u + d)`` integrated by the same
semi-implicit Euler step MuJoCo uses, and the controller of ``rhonn_mj`` in its numpy
reference form: eq. 9-11, 15, 17, 25, 30, 37, 38) as one discrete-time
``control.nlsys`` with ``dt`` = 1 ms, run by ``control.input_output_response``. Both run
in this process, interleaved, best of ``repeats``; one JSON line compares their wall
times and tracking errors (RMS over t >= 5 s).
"""

from __future__ import annotations

import json
import sys
import time

import control
import numpy as np
from hydra import compose, initialize_config_dir

from rhonn_mj.config import register_configs
from rhonn_mj.control.normal_form import brunovsky
from rhonn_mj.control.rhonn.regressor import regressor
from rhonn_mj.control.rhonn.supervisor import indicator, supervisory_control
from rhonn_mj.resources import conf_dir
from rhonn_mj.runners.experiment import build

CONF = conf_dir()


def python_control_loop(setup):
    """The closed loop of ``setup`` as one discrete-time python-control system."""
    ctrl = setup.controller
    cfg = setup.config.controller
    sup = cfg.supervisor
    rho, n_terms, dt = ctrl.rho, ctrl.n_terms, ctrl.dt
    a_mat, b_vec, _ = brunovsky(rho)
    u_lo, u_hi = ctrl.u_limits
    net = cfg.rhonn
    p1 = getattr(ctrl, "p1", None)
    h, n_sub = setup.plant.model.opt.timestep, setup.plant.n_substeps

    def update(t, x, inputs, params):
        q, v = x[0], x[1]
        x_hat = x[2 : 2 + rho]
        w1 = x[2 + rho : 2 + rho + n_terms]
        w2 = x[2 + rho + n_terms : 2 + rho + 2 * n_terms].copy()
        xi = x[2 + rho + 2 * n_terms :].copy()
        ref, d = inputs[: rho + 1], inputs[rho + 1]
        y = q
        xi_err = y - xi[0]
        xi = xi + dt * (a_mat @ xi + ctrl.k_obs * xi_err)
        z = regressor(x_hat, ctrl.exponents, alpha=net.alpha, beta=net.beta, eps=net.eps)
        g_hat = w2 @ z
        if g_hat < cfg.g_min:
            w2 += (cfg.g_min - g_hat) * z / (z @ z)
            g_hat = cfg.g_min
        f_hat = w1 @ z
        u_main = (-f_hat + ref[rho] + ctrl.k_ctrl @ (ref[:rho] - x_hat)) / g_hat  # eq. (25)
        u = u_main
        if sup.enabled:
            e = np.concatenate([[ref[0] - y], ref[1:rho] - xi[1:]])
            e_norm = abs(e[0]) if sup.norm == "output" else np.linalg.norm(e)
            u_s = supervisory_control(
                e,
                u_main,
                ref[rho],
                p1=p1,
                k_ctrl=ctrl.k_ctrl,
                f_upper=sup.f_upper,
                g_lower=sup.g_lower,
                boundary_layer=sup.boundary_layer,
            )
            u = u_main + indicator(e_norm, sup.a, sup.m_e) * u_s  # eq. (30)
        u = min(max(float(u), u_lo), u_hi)
        y_err = y - x_hat[0]
        x_hat_next = x_hat + dt * (
            a_mat @ x_hat + b_vec * (f_hat + g_hat * u) + ctrl.k_obs * y_err
        )  # eq. (15)
        w1_next = w1 + dt * cfg.gamma1 * (z * y_err - cfg.kappa1 * w1)  # eq. (17)
        w2_next = w2 + dt * cfg.gamma2 * (z * u * y_err - cfg.kappa2 * w2)
        for _ in range(n_sub):  # the arm, semi-implicit Euler like MuJoCo's
            v = v + h * (-9.8 * np.sin(q) + 2.0 * (u + d))
            q = q + h * v
        return np.concatenate([[q, v], x_hat_next, w1_next, w2_next, xi])

    n_states = 2 + 2 * rho + 2 * n_terms
    system = control.nlsys(
        update,
        lambda t, x, u, params: x[:1],
        inputs=rho + 2,
        outputs=1,
        states=n_states,
        dt=dt,
        name="closed_loop",
    )
    x0 = np.zeros(n_states)
    x0[2 + rho + n_terms : 2 + rho + 2 * n_terms] = ctrl.w2[0]
    return system, x0


def main(argv: list[str]) -> dict:
    repeats = int(next((a.split("=", 1)[1] for a in argv if a.startswith("repeats=")), 3))
    register_configs()
    with initialize_config_dir(config_dir=str(CONF), version_base=None):
        cfg = compose("config", overrides=["experiment=paper_sim2", "recording=off"])
    setup = build(cfg)
    n = setup.reference.shape[0]
    t = np.arange(n) * setup.plant.control_period
    late = t >= setup.config.metrics.t_start
    system, x0 = python_control_loop(setup)
    inputs = np.vstack([setup.reference.T, setup.disturbance[None, :]])

    suite_s, pc_s = [], []
    for _ in range(repeats):
        result = setup.simulate(truth=False)
        suite_s.append(result.loop_wall_s)
        start = time.perf_counter()
        response = control.input_output_response(system, t, inputs, x0)
        pc_s.append(time.perf_counter() - start)
    e_suite = result.tracking_error[late]
    e_pc = setup.reference[late, 0] - response.states[0, late]
    out = {
        "control_steps": n,
        "suite_loop_s": min(suite_s),
        "python_control_s": min(pc_s),
        "speedup": min(pc_s) / min(suite_s),
        "suite_rms_tracking_error": float(np.sqrt(np.mean(e_suite**2))),
        "python_control_rms_tracking_error": float(np.sqrt(np.mean(e_pc**2))),
    }
    print(json.dumps(out))
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
