"""Many plants, one controller setting, in lockstep: the closed loop on ``mujoco.batch``.

The paper's claim is that one model-free controller serves helicopters of different
types and parameters. A fleet tests it at scale: ``nsim`` copies of a plant, each with
its own physical parameters (sampled log-uniformly within a factor ``spread`` of the
config's values), stepped together by ``mujoco.batch.Batch`` on a thread pool, and one
controller (any kind but the oracle, from ``controller.kind``) with ``nsim`` rows of
state driving them all with the same compiled step. Per control period::

    y = sensordata[:, adr]                      # (nsim,), the sensed outputs
    u = controller.step(t, y, r)                # (nsim,)
    ctrl[:, a] = u; qfrc_applied[:, dof] = d(t)
    batch.step(nstep=n_substeps, stage=VEL)     # sensors of the new state, as MujocoPlant

``Batch.step`` plus a forward pass to the velocity stage gives the same trajectory as
:class:`~rhonn_mj.plant.mujoco_plant.MujocoPlant`'s ``mj_step2``/``mj_step1`` split (tested bit for bit).
The suite's sensor model (noise, quantization, suite delay) is not applied in a fleet;
MuJoCo's native sensor delay is. A simulation that goes non-finite or that MuJoCo resets
(its time falls behind) is marked diverged at that time; the others run on.

This module imports mujoco (it is the fleet runner, beside the plant).
"""

from __future__ import annotations

import json
import time as _time
from pathlib import Path

import mujoco
import mujoco.batch
import numpy as np

from rhonn_mj.config import FleetConfig
from rhonn_mj.control.registry import make_controller
from rhonn_mj.plant.mujoco_plant import PARAMETERS, MujocoPlant
from rhonn_mj.runners.experiment import build, resolve_model_path

__all__ = ["sample_parameters", "simulate_fleet", "run_fleet"]


def sample_parameters(base: dict[str, float | None], config: FleetConfig) -> list[dict]:
    """Per-simulation parameters: ``base`` with the ``vary`` entries scaled at random.

    Raises ValueError naming ``fleet.*`` for a bad size, spread or parameter name, or a
    varied parameter that the plant config leaves unset (there is no value to scale).
    """
    if config.nsim < 1:
        raise ValueError(f"fleet.nsim must be >= 1, got {config.nsim}")
    if not (np.isfinite(config.spread) and config.spread >= 1.0):
        raise ValueError(f"fleet.spread must be a finite factor >= 1, got {config.spread}")
    unknown = sorted(set(config.vary) - set(PARAMETERS))
    if unknown:
        raise ValueError(f"fleet.vary: unknown parameter(s) {unknown}; known: {sorted(PARAMETERS)}")
    for name in config.vary:
        if base.get(name) is None:
            raise ValueError(
                f"fleet.vary: plant.{name} has no value in this plant config to vary around; "
                f"set plant.{name}"
            )
    rng = np.random.default_rng([config.seed, 3])  # stream 3 of the seed
    log_spread = np.log(config.spread)
    out = []
    for _ in range(config.nsim):
        params = dict(base)
        for name in config.vary:
            params[name] = base[name] * float(np.exp(rng.uniform(-log_spread, log_spread)))
        out.append(params)
    return out


def simulate_fleet(
    plants: list[MujocoPlant],
    controller,
    *,
    reference: np.ndarray,
    disturbance: np.ndarray,
    nthread: int = 0,
) -> dict[str, np.ndarray]:
    """Run ``len(plants)`` closed loops in lockstep; ``controller`` has ``nsim = len(plants)``.

    The plants must come from the same MJCF (same structure) and may differ in their
    parameters. Returns arrays with a leading simulation axis: ``y`` (S, N), ``x_true``
    (S, N, rho), ``u`` (S, N), ``time`` (N,), ``reference`` (N, rho + 1), ``status``
    (S,) of "ok"/"diverged", ``diverged_at`` (S,) (NaN if ok) and ``loop_wall_s``.
    """
    nsim = len(plants)
    if controller.nsim != nsim:
        raise ValueError(f"the controller drives {controller.nsim} simulations, not {nsim}")
    first = plants[0]
    n, width = reference.shape
    rho = width - 1
    dt, n_sub = first.control_period, first.n_substeps
    batch = mujoco.batch.Batch(first.model, nsim, nthread)
    batch.set_models([p.model for p in plants])
    key = mujoco.mj_name2id(first.model, mujoco.mjtObj.mjOBJ_KEY, "home")
    vel_stage = int(mujoco.mjtStage.mjSTAGE_VEL)
    batch.reset(keyframe=np.full(nsim, key), stage=vel_stage)
    sensordata, ctrl = batch.bind("sensordata"), batch.bind("ctrl")
    qfrc, qpos, qvel = batch.bind("qfrc_applied"), batch.bind("qpos"), batch.bind("qvel")
    qacc, sim_time = batch.bind("qacc"), batch.bind("time")

    times = np.arange(n) * dt
    y = np.empty((nsim, n))
    x_true = np.empty((nsim, n, rho))
    u_all = np.empty((nsim, n))
    diverged_at = np.full(nsim, np.nan)
    adr, act, dof, qadr = first.sensor_adr, first.actuator_id, first.dof, first.qpos_adr
    wall = _time.perf_counter()
    for k in range(n):
        yk = sensordata[:, adr]
        y[:, k] = yk
        x_true[:, k, 0] = qpos[:, qadr]
        if rho > 1:
            x_true[:, k, 1] = qvel[:, dof]
        if rho > 2:
            x_true[:, k, 2] = qacc[:, dof]
        try:
            u = controller.step(times[k], y[:, k], reference[k])
        except FloatingPointError:
            u = controller.outputs[:, 0]
            bad = ~np.isfinite(u) & np.isnan(diverged_at)
            diverged_at[bad] = times[k]
        u_all[:, k] = u
        ctrl[:, act] = np.where(np.isfinite(u), u, 0.0)
        qfrc[:, dof] = disturbance[k]
        batch.step(nstep=n_sub, stage=vel_stage)
        reset = (sim_time < times[k] + 0.5 * dt) & np.isnan(diverged_at)  # MuJoCo reset it
        diverged_at[reset] = times[k]
    wall = _time.perf_counter() - wall
    status = np.where(np.isnan(diverged_at), "ok", "diverged")
    return {
        "time": times,
        "reference": reference,
        "y": y,
        "x_true": x_true,
        "u": u_all,
        "status": status,
        "diverged_at": diverged_at,
        "loop_wall_s": np.array(wall),
    }


def run_fleet(cfg, *, out_dir=".", quiet: bool = False) -> dict:
    """Build the experiment of ``cfg`` for ``fleet.nsim`` sampled plants, run it, write
    ``fleet.json`` (per-simulation parameters and errors, and a summary) and ``fleet.npz``."""
    setup = build(cfg)  # validates every setting on one plant first
    c = setup.config
    params = sample_parameters(c.plant.parameters(), c.fleet)
    plants = [
        MujocoPlant(
            resolve_model_path(c.plant.mjcf),
            actuator=c.plant.actuator,
            sensor=c.plant.sensor,
            relative_degree=c.plant.relative_degree,
            control_period=c.sim.control_period,
            parameters=p,
            sensor_model=c.sensor,
            seed=c.seed,
        )
        for p in params
    ]
    controller = make_controller(
        c.controller,
        relative_degree=c.plant.relative_degree,
        dt=c.sim.control_period,
        u_limits=setup.plant.ctrl_range,
        nsim=c.fleet.nsim,
    )
    out = simulate_fleet(
        plants,
        controller,
        reference=setup.reference,
        disturbance=setup.disturbance,
        nthread=c.fleet.nthread,
    )
    late = out["time"] >= c.metrics.t_start
    err = out["reference"][None, late, 0] - out["x_true"][:, late, 0]
    ok = out["status"] == "ok"
    rms = np.sqrt(np.mean(err**2, axis=1))
    peak = np.max(np.abs(err), axis=1)
    steps = out["time"].size * c.fleet.nsim
    summary = {
        "nsim": c.fleet.nsim,
        "vary": list(c.fleet.vary),
        "spread": c.fleet.spread,
        "diverged": int((~ok).sum()),
        "median_rms_tracking_error": float(np.median(rms[ok])) if ok.any() else None,
        "worst_rms_tracking_error": float(np.max(rms[ok])) if ok.any() else None,
        "worst_max_tracking_error": float(np.max(peak[ok])) if ok.any() else None,
        "loop_wall_s": float(out["loop_wall_s"]),
        "loop_s_per_sim_step": float(out["loop_wall_s"]) / steps,
    }
    runs = [
        {
            "parameters": {k: params[i][k] for k in c.fleet.vary},
            "status": str(out["status"][i]),
            "diverged_at": None if ok[i] else float(out["diverged_at"][i]),
            "rms_tracking_error": float(rms[i]) if ok[i] else None,
            "max_tracking_error": float(peak[i]) if ok[i] else None,
        }
        for i in range(c.fleet.nsim)
    ]
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "fleet.json").write_text(json.dumps({"summary": summary, "runs": runs}, indent=2))
    np.savez(out_dir / "fleet.npz", **out)
    if not quiet:
        print(f"fleet of {c.fleet.nsim} x {c.name} ({c.plant.name}), {out_dir.resolve()}")
        for key, value in summary.items():
            print(f"  {key:<28} {value}")
    return summary
