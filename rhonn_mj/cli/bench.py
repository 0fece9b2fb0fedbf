"""Speed of the closed loop against bare MuJoCo stepping, and the start-up, as one JSON line.

    rhonn-bench [experiment=paper_sim2] [repeats=5] [fleet_nsim=1024] [--config-dir DIR]
    rhonn-bench --startup [repeats=5]      # the start-up section alone

Measures, in the same process and interleaved (the machines are shared and noisy,
so compare ratios from one run, not absolute numbers across runs):

- ``loop_s_per_step``: wall seconds per control step of the closed loop of the
  experiment with recording off (best of ``repeats``), the way ``Setup.simulate`` runs
  it: compiled (:mod:`rhonn_mj.sim.compiled_loop`) when the controller has a compiled
  step (``loop_compiled``), else the Python loop; ``loop_python_s_per_step`` the Python
  reference loop (``Setup.simulate(compiled=False)``);
- ``physics_s_per_step``: bare ``mj_step`` of the same model over the same horizon,
  per control period, called from Python (best of ``repeats``), and
  ``physics_c_s_per_step`` the same called from compiled code (no Python in between);
  ``loop_over_physics`` and ``loop_over_physics_c`` the loop over each;
- the same for the rig, ``experiment=heli_course`` with its own controller:
  ``rig_loop_s_per_step``, ``rig_physics_s_per_step``, ``rig_loop_over_physics``, ...;
- ``fleet_s``: ``fleet_nsim`` heli rigs (parameters varied as ``fleet.vary=[yaw_inertia,
  yaw_damping,tail_lag]``, spread 2) over the first 2 s of ``heli_course``, the whole
  fleet's closed loop (:func:`rhonn_mj.runners.fleet.simulate_fleet`, every thread),
  against ``fleet_physics_s``, bare ``mj_step`` of the same models over the same
  horizon, each thread stepping its rows' whole horizon in one call
  (``fleet_over_physics``), and ``fleet_replay_s``, the physics alone of the fleet's
  own trajectories (its recorded controls replayed: a controlled rig needs solver
  iterations a rig at rest does not), ``fleet_over_replay``; best of ``repeats``;
  the fleet's record (100 MB for 1024 rigs) is allocated and its pages touched before
  the loop's clock starts, as :func:`~rhonn_mj.sim.compiled_loop.simulate_batch` does
  for every run; ``fleet_kernel_ns_per_row_step``, the controller's compiled step alone
  on the fleet's recorded outputs, in the loop's groups of rows, one thread, against
  ``fleet_physics_ns_per_row_step``, the bare physics per row and step in thread time;
  ``fleet_nsim=0`` skips it;
- ``loop_s``: the whole loop for the horizon, to compare with the 0.47 s that the same
  loop written with python-control's ``input_output_response`` takes (issue 2);
- ``record_s``: writing the headless ``.rrd`` of a finished run in one go
  (:func:`rhonn_mj.recording.recorder.record`, no scene);
- ``record_loop_overhead``: what recording the way ``experiments/run.py`` does it (file
  mode, 3D scene at 50 Hz, the record handed to a recorder process through shared
  memory, :mod:`rhonn_mj.recording.streaming`) adds to the loop's wall time, relative to
  the loop without recording (median over ``repeats`` interleaved pairs);
  ``record_run_overhead``: the same for start + loop + finish, which includes waiting
  for the recorder process (a fresh interpreter that imports rerun) to start and finish;
- ``stream_loop_overhead``, ``stream_run_overhead``: the same in connect mode,
  streaming to a headless Rerun gRPC server (``rerun --serve-grpc``) in another process;
- ``import_rerun_s``: importing rerun in a fresh interpreter, paid once per process;
- ``controllers``: for the experiment's controller and the first preset of every other
  controller kind of the plant's family in ``conf/compare.yaml``, the loop's wall
  seconds per control step (best of ``repeats``, the controllers interleaved) and its
  ratio to the experiment's own (RHONN) controller, ``over_rhonn``;
- ``startup``: the wall time of whole processes, each best of ``repeats``, interleaved,
  after one warm-up round (the numba cache warm): ``run_s``, a 2 s ``paper_sim1`` run with
  recording off (:data:`STARTUP_RUN`, ``python -m rhonn_mj.cli.run``), against
  ``import_mujoco_numpy_s``, ``python -c "import mujoco, numpy"``; ``run_over_import``
  is their ratio. The stages between (:data:`STARTUP_STAGES`, each a process doing the
  one before and more) say what costs what, each as ``<stage>_over_import``. Each runs
  in the user's environment (without the ``MUJOCO_GL=disable`` that importing
  :mod:`rhonn_mj.cli` sets; the run and the entry point's stage set it themselves).
"""

from __future__ import annotations

import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numba
import numpy as np
from omegaconf import OmegaConf

from rhonn_mj.cli import MUJOCO_GL_SET
from rhonn_mj.cli.common import check_config_dirs, compose_config
from rhonn_mj.control.registry import make_controller
from rhonn_mj.plant.batch_plant import BatchPlant
from rhonn_mj.recording.recorder import record
from rhonn_mj.resources import conf_dir
from rhonn_mj.runners.exit_status import EXIT_CODES, SettingError
from rhonn_mj.runners.experiment import _start_recording, build
from rhonn_mj.runners.fleet import build_plants, sample_parameters, simulate_fleet
from rhonn_mj.sim.compiled_loop import GROUP, has_kernel
from rhonn_mj.sim.metrics import compute_metrics

#: The user's config dirs (``--config-dir``, ``hydra.searchpath``), as search-path entries.
_SEARCH: list[str] = []


def _without_config_dir(argv: list[str]) -> list[str]:
    """``argv`` without ``--config-dir DIR`` / ``-cd DIR`` and ``hydra.searchpath=...``
    (their dirs are in _SEARCH)."""
    out, skip = [], False
    for arg in argv:
        if skip:
            skip = False
        elif arg in ("--config-dir", "-cd"):
            skip = True
        elif not arg.startswith("--config-dir=") and not arg.lstrip("+").startswith(
            "hydra.searchpath="
        ):
            out.append(arg)
    return out


def _compose(overrides: list[str]):
    """The run config of ``overrides`` on the shipped configs and the user's."""
    return compose_config("config", overrides, _SEARCH)


#: The run whose start-up is measured (``startup``).
STARTUP_RUN = ["experiment=paper_sim1", "sim.duration=2", "metrics.t_start=1", "recording=off"]

#: What a run's process does before its loop, cumulatively (``startup``): the yardstick,
#: the big imports, numba's first call of a cached function (its typing and lowering
#: registries, and scipy.linalg, which numba imports for BLAS), every import of the entry
#: point, and composing the config once (Hydra's ``@hydra.main`` composes it twice).
STARTUP_STAGES = {
    "import_mujoco_numpy": "import mujoco, numpy",
    "import_hydra_numba": "import mujoco, numpy, hydra, omegaconf, numba",
    "numba_first_cached_call": "import mujoco, numpy, hydra, omegaconf, numba, sys; "
    "sys.path.insert(0, '.'); import _numba_probe; _numba_probe.f(1.0)",
    "import_entry_point": "import rhonn_mj.cli.run",
    "compose": "import rhonn_mj.cli.run; from rhonn_mj.cli.common import compose_config; "
    f"compose_config('config', {STARTUP_RUN!r})",
}

_NUMBA_PROBE = "import numba\n\n\n@numba.njit(cache=True)\ndef f(x):\n    return x + 1\n"


def _startup_costs(repeats: int) -> dict:
    """``startup`` (module docstring): best-of-``repeats`` wall times of whole processes."""
    commands = {name: [sys.executable, "-c", code] for name, code in STARTUP_STAGES.items()}
    commands["run"] = [sys.executable, "-m", "rhonn_mj.cli.run", *STARTUP_RUN, "overwrite=true"]
    best = dict.fromkeys(commands, float("inf"))
    env = dict(os.environ)
    if MUJOCO_GL_SET:  # the yardstick and the stages as a user's Python would run them
        env.pop("MUJOCO_GL")
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "_numba_probe.py").write_text(_NUMBA_PROBE)
        for k in range(repeats + 1):  # round 0 warms the caches (numba, the file system)
            for name, cmd in commands.items():
                extra = [f"hydra.run.dir={tmp}/run"] if name == "run" else []
                start = time.perf_counter()
                subprocess.run([*cmd, *extra], cwd=tmp, env=env, check=True, capture_output=True)
                if k:
                    best[name] = min(best[name], time.perf_counter() - start)
    base = best["import_mujoco_numpy"]
    out = {"startup_repeats": repeats, "startup_run": " ".join(STARTUP_RUN)}
    out.update({f"startup_{name}_s": value for name, value in best.items()})
    out.update({f"startup_{name}_over_import": value / base for name, value in best.items()})
    return out


def _bad_setting(message: str) -> None:
    """One line on stderr and exit status 2, as every entry point does for a bad setting."""
    print(f"error: {message}", file=sys.stderr)
    raise SystemExit(EXIT_CODES["setting"])


def main(argv: list[str] | None = None) -> dict:
    """The benchmark of ``argv`` (default ``sys.argv[1:]``); prints and returns its JSON."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        raise SystemExit(0)
    global _SEARCH
    try:
        _SEARCH = [f"file://{d}" for d in check_config_dirs(argv)]
    except SettingError as exc:
        _bad_setting(str(exc))
    argv = _without_config_dir(argv)
    startup_only = "--startup" in argv
    argv = [a for a in argv if a != "--startup"]
    repeats, fleet_nsim = 5, 1024
    overrides = []
    for arg in argv:
        for name, low in (("repeats", 1), ("fleet_nsim", 0)):
            if arg.startswith(f"{name}="):
                try:
                    value = int(arg.split("=", 1)[1])
                except ValueError:
                    value = None
                if value is None or value < low:
                    _bad_setting(f"{name} must be an integer >= {low}, got {arg!r}")
                if name == "repeats":
                    repeats = value
                else:
                    fleet_nsim = value
                break
        else:
            overrides.append(arg)
    if startup_only:
        if overrides:
            _bad_setting(f"--startup takes only repeats=N, got {' '.join(overrides)!r}")
        out = _startup_costs(repeats)
        print(json.dumps(out))
        return out
    if not any(a.startswith("experiment=") for a in overrides):
        overrides.append("experiment=paper_sim2")
    try:
        cfg = _compose([*overrides, "recording.mode=off"])
        setup = build(cfg)
    except Exception as exc:  # a bad setting: the message names it
        _bad_setting(str(exc).strip().splitlines()[0])
    n = setup.reference.shape[0]
    plant = setup.plant

    rig_setup = build(_compose(["experiment=heli_course", "recording=off"]))
    arm = _loop_costs(setup, repeats)
    rig = _loop_costs(rig_setup, repeats)
    result = arm.pop("result")
    rig.pop("result")
    fleet = _fleet_costs(fleet_nsim, repeats) if fleet_nsim else {}
    record_s = []

    metrics = compute_metrics(
        result, t_start=setup.config.metrics.t_start, sim_time_s=n * plant.control_period
    )
    config_yaml = OmegaConf.to_yaml(cfg)
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            start = time.perf_counter()
            record(
                result, config=config_yaml, metrics=metrics, mode="file", path=Path(tmp) / "run.rrd"
            )
            record_s.append(time.perf_counter() - start)

    controllers = _controller_costs(overrides, setup, repeats)
    record_overhead = _recording_overhead(setup, "file", repeats)
    stream_overhead = _streaming_overhead(setup, repeats)
    out = {
        "experiment": setup.config.name,
        "control_steps": n,
        "loop_s": arm["loop_s_per_step"] * n,
        **arm,
        "rig_experiment": rig_setup.config.name,
        "rig_control_steps": rig_setup.reference.shape[0],
        **{f"rig_{key}": value for key, value in rig.items()},
        **fleet,
        "record_s": min(record_s),
        "record_loop_overhead": record_overhead["loop"],
        "record_run_overhead": record_overhead["run"],
        "stream_loop_overhead": stream_overhead["loop"],
        "stream_run_overhead": stream_overhead["run"],
        "import_rerun_s": _import_time(),
        "controllers": controllers,
        **_startup_costs(repeats),
        "rms_tracking_error": metrics["rms_tracking_error"],
        "status": metrics["status"],
    }
    print(json.dumps(out))
    return out


def _loop_costs(setup, repeats: int) -> dict:
    """The loop (as Setup.simulate runs it, and the Python reference loop) and the bare
    physics (from Python, from compiled code) of ``setup``, per control step, best of
    ``repeats`` interleaved; ``result`` the last run of the loop."""
    n = setup.reference.shape[0]
    plant = setup.plant
    batch = BatchPlant([plant])
    best = dict.fromkeys(("loop", "python", "physics", "physics_c"), float("inf"))
    result = None
    for _ in range(repeats):
        result = setup.simulate(truth=False)
        best["loop"] = min(best["loop"], result.loop_wall_s)
        python = setup.simulate(truth=False, compiled=False)
        best["python"] = min(best["python"], python.loop_wall_s)

        plant.reset()
        m, d = plant.model, plant.data
        start = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(m, d, plant.n_substeps)
        best["physics"] = min(best["physics"], time.perf_counter() - start)

        plant.reset()
        start = time.perf_counter()
        batch.bare_steps(n * plant.n_substeps)
        best["physics_c"] = min(best["physics_c"], time.perf_counter() - start)
    return {
        "loop_s_per_step": best["loop"] / n,
        "physics_s_per_step": best["physics"] / n,
        "loop_over_physics": best["loop"] / best["physics"],
        "loop_compiled": batch.compiled and has_kernel(setup.controller),
        "loop_python_s_per_step": best["python"] / n,
        "python_over_loop": best["python"] / best["loop"],
        "physics_c_s_per_step": best["physics_c"] / n,
        "loop_over_physics_c": best["loop"] / best["physics_c"],
        "result": result,
    }


def _fleet_costs(nsim: int, repeats: int) -> dict:
    """``fleet_s`` against ``fleet_physics_s`` and ``fleet_replay_s`` (module docstring)."""
    overrides = [
        "experiment=heli_course",
        "recording=off",
        "sim.duration=2",
        "metrics.t_start=1",
        f"fleet.nsim={nsim}",
        "fleet.vary=[yaw_inertia,yaw_damping,tail_lag]",
        "fleet.spread=2",
    ]
    setup = build(_compose(overrides))
    c = setup.config
    params = sample_parameters(c.plant.parameters(), c.fleet)
    plants = build_plants(c, params, range(nsim))
    controller = make_controller(
        c.controller,
        relative_degree=c.plant.relative_degree,
        dt=c.sim.control_period,
        u_limits=setup.plant.ctrl_range,
        nsim=nsim,
    )
    reference, disturbance = setup.reference, setup.disturbance
    n = reference.shape[0]
    batch = BatchPlant(plants)
    # compile (or load from the cache) before timing
    simulate_fleet(plants, controller, reference=reference[:10], disturbance=disturbance[:10])
    best = dict.fromkeys(("loop", "physics", "replay"), float("inf"))
    out = None
    for _ in range(repeats):
        out = simulate_fleet(plants, controller, reference=reference, disturbance=disturbance)
        best["loop"] = min(best["loop"], out.loop_wall_s)
        batch.reset()
        start = time.perf_counter()
        batch.bare_steps(n * batch.n_substeps)
        best["physics"] = min(best["physics"], time.perf_counter() - start)
        batch.reset()
        start = time.perf_counter()
        batch.replay(out.outputs[:, :, 0], disturbance, out.stop)
        best["replay"] = min(best["replay"], time.perf_counter() - start)
    # the controller's compiled step alone, on the fleet's recorded outputs, in the loop's
    # groups of rows, one thread (the loop's controller cost per row and step)
    kernel, args = controller.kernel_args()
    y_rec = np.ascontiguousarray(out.y)
    controller.reset()
    _drive_kernel(kernel, y_rec[:, :10], reference, args, GROUP, np.zeros(nsim))
    kernel_s = float("inf")
    for _ in range(repeats):
        controller.reset()
        start = time.perf_counter()
        _drive_kernel(kernel, y_rec, reference, args, GROUP, np.zeros(nsim))
        kernel_s = min(kernel_s, time.perf_counter() - start)
    threads = numba.config.NUMBA_NUM_THREADS
    return {
        "fleet_nsim": nsim,
        "fleet_kernel_ns_per_row_step": kernel_s / (nsim * n) * 1e9,
        "fleet_physics_ns_per_row_step": best["physics"] * threads / (nsim * n) * 1e9,
        "fleet_control_steps": n,
        "fleet_controller": c.controller.kind,
        "fleet_compiled": bool(out.compiled),
        "fleet_threads": numba.config.NUMBA_NUM_THREADS,
        "fleet_diverged": int((out.status != "ok").sum()),
        "fleet_s": best["loop"],
        "fleet_physics_s": best["physics"],
        "fleet_over_physics": best["loop"] / best["physics"],
        "fleet_replay_s": best["replay"],
        "fleet_over_replay": best["loop"] / best["replay"],
    }


@numba.njit
def _drive_kernel(kernel, y_rec, reference, args, group, ybuf):  # pragma: no cover
    """The controller's compiled step on recorded outputs ``y_rec`` (nsim, N), rows in
    groups of ``group`` as the compiled loop calls it, no plant."""
    nsim, n = y_rec.shape
    for k in range(n):
        ref = reference[k : k + 1]
        for lo in range(0, nsim, group):
            hi = min(nsim, lo + group)
            for i in range(lo, hi):
                ybuf[i] = y_rec[i, k]
            kernel(ybuf, ref, args, lo, hi)


def _controller_costs(overrides: list[str], setup, repeats: int) -> dict:
    """Per-step loop cost of each controller kind of the plant's family (module docstring)."""
    family = OmegaConf.load(conf_dir() / "compare.yaml").families
    plant = setup.config.plant.name
    presets = {}
    for f in family.values():
        if plant in f.plants:
            for entry in reversed(f.controllers):  # the first preset of each kind
                presets[entry.kind] = entry.preset
    setups = {setup.controller.kind + " (experiment)": setup}
    for kind, preset in presets.items():
        if kind == setup.controller.kind:
            continue
        cfg = _compose([*overrides, f"controller={preset}", "recording=off"])
        setups[f"{kind} ({preset})"] = build(cfg)
    best = {name: float("inf") for name in setups}
    for _ in range(repeats):
        for name, s in setups.items():
            best[name] = min(best[name], s.simulate(truth=False).loop_wall_s)
    n = setup.reference.shape[0]
    ref = best[setup.controller.kind + " (experiment)"]
    return {
        name: {"loop_s_per_step": value / n, "over_rhonn": value / ref}
        for name, value in best.items()
    }


def _recording_overhead(setup, mode: str, repeats: int, address: str | None = None) -> dict:
    """Overheads of recording in `mode`, from pairs of runs interleaved in one process.

    ``loop``: the hooked loop's wall time over the plain loop's, minus 1 (median of the
    pairs); ``run``: the same for start + loop + finish, which includes waiting for the
    recorder process to start (a fresh interpreter importing rerun) and to finish.
    """
    rec_cfg = setup.config.recording
    saved = (rec_cfg.mode, rec_cfg.address)
    rec_cfg.mode, rec_cfg.address = mode, address
    plant = setup.plant
    base, total, loop = [], [], []
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for _ in range(repeats):
                result = setup.simulate(truth=False)
                base.append(result.loop_wall_s)
                plant.reset()  # the scene's first frame is the start pose
                start = time.perf_counter()
                live = _start_recording(setup, Path(tmp))
                result = setup.simulate(  # as run() does: no hook if none is needed
                    truth=False,
                    hook=live if live.needs_hook else None,
                    hook_every=live.hook_every,  # a scene frame, or a stretch
                    out=live.out,
                )
                loop.append(result.loop_wall_s)
                live.finish(result, {"status": result.status})
                # the truth f, g are computed with or without recording: not counted
                total.append(time.perf_counter() - start)
    finally:
        rec_cfg.mode, rec_cfg.address = saved
    return {
        "loop": statistics.median((t - b) / b for t, b in zip(loop, base, strict=True)),
        "run": statistics.median((t - b) / b for t, b in zip(total, base, strict=True)),
    }


def _streaming_overhead(setup, repeats: int):
    """`_recording_overhead` in connect mode against a local headless gRPC server."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    rerun_cli = Path(sys.executable).with_name("rerun")
    server = subprocess.Popen(
        [
            str(rerun_cli),
            "--serve-grpc",
            "--bind",
            "127.0.0.1",
            "--port",
            str(port),
            "--server-memory-limit",
            "2GB",
        ],
        stdout=subprocess.DEVNULL,
        start_new_session=True,  # the wrapper starts the viewer binary: stop the group
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
                break
            except OSError:
                time.sleep(0.1)
        address = f"rerun+http://127.0.0.1:{port}/proxy"
        return _recording_overhead(setup, "connect", repeats, address)
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=10)


def _import_time() -> float:
    code = "import time; t = time.perf_counter(); import rerun; print(time.perf_counter() - t)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def cli() -> None:
    """``rhonn-bench``: :func:`main` on ``sys.argv``."""
    main()


if __name__ == "__main__":
    cli()
