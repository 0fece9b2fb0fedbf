"""One experiment from a composed config: build, validate, simulate, write the outputs.

:func:`run` is the plain function behind ``experiments/run.py``; tests call it
directly. It builds every part from the config first, so a bad setting raises a
``ValueError`` naming it before any simulation step; then it runs the loop and writes,
into ``out_dir``:

- ``metrics.json``  see :func:`rhonn_mj.sim.metrics.compute_metrics`
- ``trajectory.npz`` every array of the :class:`~rhonn_mj.sim.result.Result`
- ``run.rrd``        the Rerun recording (``recording.mode=file``)

Each file is written to a temporary name and renamed into place, metrics.json last,
listing the files that exist (:mod:`rhonn_mj.files`). A run that diverges
keeps what it recorded: all three are written with ``status: "diverged"``. A run stopped
by an exception, Ctrl-C or SIGTERM writes them too, with ``status: "error"``
(``"interrupted"``), then re-raises it.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields, is_dataclass
from pathlib import Path

import numpy as np
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import MissingMandatoryValue, OmegaConfBaseException

from rhonn_mj.config import Config, FleetConfig
from rhonn_mj.control.registry import controller_config, make_controller
from rhonn_mj.files import (
    RUN_FILES,
    atomic_write,
    signals_deferred,
    terminate_as_interrupt,
    write_text,
)
from rhonn_mj.plant.batch_plant import BatchPlant
from rhonn_mj.plant.mujoco_plant import MujocoPlant
from rhonn_mj.resources import resolve_model_path
from rhonn_mj.runners.exit_status import SettingError
from rhonn_mj.runners.validation import check_config, check_memory
from rhonn_mj.signals.disturbances import make_disturbance
from rhonn_mj.signals.references import make_reference
from rhonn_mj.sim.compiled_loop import has_kernel, note_python_loop
from rhonn_mj.sim.loop import simulate
from rhonn_mj.sim.metrics import compute_metrics, format_summary
from rhonn_mj.sim.protocols import Controller
from rhonn_mj.sim.result import Result

__all__ = ["Setup", "build", "run", "resolve_model_path"]


def as_config(cfg: DictConfig | Config) -> Config:
    """The typed :class:`Config` of a composed Hydra config (validated by OmegaConf).

    A key that is not in the schema (added with ``+key=value``, which the merge would
    otherwise keep or drop silently) is a ValueError naming it.
    """
    if not isinstance(cfg, Config):
        schema = Config()
        schema.controller = None  # typed by the controller's own schema, below
        node = cfg
        cfg = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(schema), node))
        cfg.controller = controller_config(cfg.controller)
        _check_known_keys(node, cfg)
        return cfg
    cfg.controller = controller_config(cfg.controller)
    return cfg


def _check_known_keys(node, typed, prefix: str = "") -> None:
    """ValueError naming the first key of ``node`` that the dataclass ``typed`` lacks."""
    if is_dataclass(typed) and OmegaConf.is_dict(node):
        names = {f.name for f in fields(typed)}
        for key in node:
            if key not in names:
                raise ValueError(
                    f"{prefix}{key}: no such setting (known: {', '.join(sorted(names))})"
                )
            _check_known_keys(node[key], getattr(typed, key), f"{prefix}{key}.")
    elif isinstance(typed, list) and OmegaConf.is_list(node):
        for i, (item, value) in enumerate(zip(node, typed, strict=False)):
            _check_known_keys(item, value, f"{prefix}{i}.")


@dataclass
class Setup:
    """Everything a run needs, built and validated from a config."""

    config: Config
    plant: MujocoPlant
    controller: Controller
    reference: np.ndarray  # (N, rho + 1)
    disturbance: np.ndarray  # (N,)

    def simulate(self, *, compiled: bool | None = None, **kwargs) -> Result:
        """Reset the controller and the plant and run the loop over the whole horizon.

        ``compiled``: None runs the compiled loop (:mod:`rhonn_mj.sim.compiled_loop`, the
        same numbers) whenever the plant and the controller have one, else the Python
        loop; False the Python reference loop; True requires the compiled loop
        (ValueError if there is none). Other keyword arguments go to
        :func:`rhonn_mj.sim.loop.simulate` (truth, hook, out, ...).
        """
        self.controller.reset()
        self.plant.reset()
        kwargs.setdefault("divergence_bound", self.config.metrics.divergence_bound)
        rows = None
        if compiled is not False:
            rows = BatchPlant([self.plant])  # a view of the plant, its compiled surface
            if not (rows.compiled and has_kernel(self.controller)):
                if compiled:
                    raise ValueError(
                        f"no compiled loop for controller.kind={self.controller.kind!r} on "
                        "this plant (the controller needs kernel_args(); the plant "
                        "MujocoPlant's own measure/actuate/advance)"
                    )
                if rows.compiled:  # the controller has no compiled step: say so, once
                    note_python_loop(self.controller)
                rows = None
        return simulate(
            self.plant,
            self.controller,
            reference=self.reference,
            disturbance=self.disturbance,
            compiled=rows,
            **kwargs,
        )


def build(cfg: DictConfig | Config) -> Setup:
    """Build and validate the plant, controller, reference and disturbance of ``cfg``."""
    c = as_config(cfg)
    _check_run_settings(c)
    check_config(c)
    plant = MujocoPlant(
        resolve_model_path(c.plant.mjcf),
        actuator=c.plant.actuator,
        sensor=c.plant.sensor,
        relative_degree=c.plant.relative_degree,
        control_period=c.sim.control_period,
        parameters=c.plant.parameters(),
        sensor_model=c.sensor,
        **c.plant.options(),
        seed=c.seed,
    )
    n = _control_steps(c)
    t = np.arange(n) * c.sim.control_period
    reference = make_reference(c.reference)(t, c.plant.relative_degree)
    disturbance = make_disturbance(c.disturbance, seed=c.seed)(t)
    controller = make_controller(
        c.controller,
        relative_degree=c.plant.relative_degree,
        dt=c.sim.control_period,
        u_limits=plant.ctrl_range,
        truth=lambda: plant.truth_channel(disturbance),  # called for the oracle only
    )
    return Setup(c, plant, controller, reference, disturbance)


def _start_recording(setup: Setup, out_dir: Path):
    """The recording hook of the run (:mod:`rhonn_mj.recording.streaming`), None for mode off."""
    rec = setup.config.recording
    if rec.mode == "off":
        return None
    from rhonn_mj.plant.scene import SceneCapture
    from rhonn_mj.recording.streaming import open_recording

    c = setup.config
    plant = setup.plant
    scene = SceneCapture(plant.model, plant.data, duration=c.sim.duration, fps=rec.scene_fps)
    n = setup.reference.shape[0]
    return open_recording(
        rec.mode,
        recorder=dict(
            mode=rec.mode,
            path=out_dir / rec.path,
            address=rec.address,
            chunk_s=rec.chunk_s,
            max_rate_hz=rec.max_rate_hz,
        ),
        # the resolved config as a plain mapping (OmegaConf.to_yaml costs ~10 ms)
        config=asdict(c),
        rho=c.plant.relative_degree,
        name=c.name,
        time=np.arange(n) * c.sim.control_period,
        reference=setup.reference,
        disturbance=setup.disturbance,
        signals=setup.controller.signals,
        scene=scene,
        steps_per_frame=scene.steps_per_frame(c.sim.control_period),
    )


def _check_run_settings(c: Config) -> None:
    """The settings of the run itself (horizon, metrics window, recording)."""
    sim = c.sim
    if not (np.isfinite(sim.control_period) and sim.control_period > 0):
        raise ValueError(f"sim.control_period must be > 0 [s], got {sim.control_period}")
    rec = c.recording
    if rec.mode not in ("file", "spawn", "connect", "off"):
        raise ValueError(
            f"recording.mode must be one of file, spawn, connect, off; got {rec.mode!r}"
        )
    for name in ("chunk_s", "scene_fps"):
        value = getattr(rec, name)
        if not (np.isfinite(value) and value > 0):
            raise ValueError(f"recording.{name} must be a finite number > 0, got {value}")
    if rec.max_rate_hz is not None and not rec.max_rate_hz > 0:
        raise ValueError(f"recording.max_rate_hz must be > 0 or null, got {rec.max_rate_hz}")
    if rec.mode == "file":
        _check_recording_path(rec.path)


def _check_recording_path(path: str) -> None:
    """``recording.path``: a ``.rrd`` name inside the run directory that is none of the
    run's other files (an absolute path or ``..`` could replace another run's files)."""
    p = Path(path)
    if p.is_absolute() or ".." in p.parts or not p.parts:
        raise ValueError(
            f"recording.path must be a relative path inside the run directory, got {path!r} "
            "(set the run directory with hydra.run.dir)"
        )
    others = {name for name in RUN_FILES if name != "run.rrd"} | {"run.log", ".hydra"}
    if p.suffix != ".rrd" or p.parts[0] in others or p.name.startswith("."):
        raise ValueError(
            f"recording.path must name a .rrd file that is not one of the run's other "
            f"outputs ({', '.join(sorted(others))}), got {path!r}"
        )


def _control_steps(c: Config) -> int:
    """The number of control steps of the horizon (after the plant checked the period)."""
    sim = c.sim
    steps = sim.duration / sim.control_period
    if not (np.isfinite(sim.duration) and sim.duration > 0 and round(steps) >= 1):
        raise ValueError(
            f"sim.duration must be at least one control period ({sim.control_period} s), "
            f"got {sim.duration}"
        )
    if abs(steps - round(steps)) > 1e-6 * steps:
        raise ValueError(
            f"sim.duration ({sim.duration} s) must be a whole number of control periods "
            f"({sim.control_period} s)"
        )
    verdict = c.metrics
    if not (np.isfinite(verdict.poor_error_fraction) and verdict.poor_error_fraction > 0):
        raise ValueError(
            "metrics.poor_error_fraction must be a finite number > 0 (the RMS error, as a "
            f"fraction of the reference's RMS deviation, from which a run tracks poorly), "
            f"got {verdict.poor_error_fraction}"
        )
    if not 0 <= verdict.poor_saturation <= 1:
        raise ValueError(
            "metrics.poor_saturation must be in [0, 1] (the fraction of the run with the "
            f"input saturated above which it tracks poorly), got {verdict.poor_saturation}"
        )
    if not 0 <= c.metrics.t_start < sim.duration:
        raise ValueError(
            f"metrics.t_start must be in [0, sim.duration = {sim.duration}) s, "
            f"got {c.metrics.t_start} (errors are measured over t >= metrics.t_start)"
        )
    # the record: y, reference (rho + 1), truth (rho + 2), disturbance and the
    # controller's columns (a dozen or two): 48 columns bound it
    check_memory(int(round(steps)), 48)
    return int(round(steps))


def _json_value(value):
    """NaN and infinities as null: metrics.json stays valid JSON."""
    if isinstance(value, float) and not np.isfinite(value):
        return None
    if isinstance(value, list):
        return [_json_value(v) for v in value]
    return value


#: The most rows a stopped run still encodes into its ``run.rrd`` (file mode). Rerun's
#: encoding of the record ran at about 2e5 rows per second here (a 2000 s arm run,
#: 2e6 rows: about 10 s), so this keeps a stop's writing near a second; a longer stopped
#: run is written without its recording (trajectory.npz holds every row), the reason in
#: metrics.json's ``recording``.
STOPPED_RECORDING_ROWS = 200_000


def _too_long_to_record(recording, result: Result, metrics: dict) -> bool:
    """A stopped run (status interrupted) whose file recording would take long to encode."""
    from rhonn_mj.recording.streaming import FileRecording

    return (
        metrics.get("status") == "interrupted"
        and isinstance(recording, FileRecording)
        and result.time.size > STOPPED_RECORDING_ROWS
    )


def _write_outputs(result: Result, metrics: dict, out_dir: Path, recording=None) -> dict:
    """Write trajectory.npz, the recording, then metrics.json, each atomically.

    ``metrics["outputs"]`` lists the files that exist complete. An interruption or an
    error while writing (a full disk) leaves no partial file: the metrics then say
    ``interrupted`` / ``error`` and name what is missing, and the exception is re-raised
    after metrics.json is written (if even that fails, there is no metrics.json and the
    exception says why). A stop signal during the metrics.json write is held back until
    the file is whole (:func:`rhonn_mj.files.signals_deferred`), then raised.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    written, failure = [], None
    try:
        with atomic_write(out_dir / "trajectory.npz") as tmp:
            result.save_npz(tmp)
        written.append("trajectory.npz")
        if recording is not None and _too_long_to_record(recording, result, metrics):
            recording.close()
            metrics["recording"] = (
                f"not written: the run was stopped, and encoding its {result.time.size} rows "
                "would outlast a scheduler's grace period; trajectory.npz holds every row"
            )
        elif recording is not None:
            path = recording.finish(result, metrics)
            if path is not None:
                written.append(Path(path).name)
    except BaseException as exc:  # keep going to say so in metrics.json
        failure = exc
        if recording is not None:
            recording.close()
        # a stopped run stays "interrupted" (its exit is 130) if the writing then fails
        stopped = isinstance(exc, KeyboardInterrupt) or metrics.get("status") == "interrupted"
        metrics["status"] = "interrupted" if stopped else "error"
        previous = f"{metrics['error']}; " if metrics.get("error") else ""
        metrics["error"] = f"{previous}while writing the outputs: {exc!r}"
    metrics["outputs"] = written
    clean = {key: _json_value(value) for key, value in metrics.items()}
    with signals_deferred():  # a stop signal now is delivered once metrics.json is whole
        write_text(out_dir / "metrics.json", json.dumps(clean, indent=2, allow_nan=False) + "\n")
    if failure is not None:
        raise failure
    return metrics


def _setting_message(exc: BaseException) -> str:
    """One line naming the setting: OmegaConf's errors carry the key as ``full_key``.

    A message of several lines is kept whole on one line (MuJoCo's XML errors name the
    element and the line of the file on their second line); OmegaConf's own errors keep
    their first line (the others repeat the key and the object type)."""
    key = getattr(exc, "full_key", None)
    lines = [line.strip() for line in str(exc).strip().splitlines() if line.strip()] or [
        type(exc).__name__
    ]
    text = lines[0] if isinstance(exc, OmegaConfBaseException) else " ".join(lines)
    if isinstance(exc, MissingMandatoryValue) and key:
        return f"{key} is mandatory and has no value (set {key}=...)"
    return f"{key}: {text}" if key and key not in text else text


def _fleet_set(c: Config) -> bool:
    """True if any fleet setting differs from its default."""
    return c.fleet != FleetConfig()


def run(cfg: DictConfig | Config, *, out_dir: str | Path = ".", quiet: bool = False) -> dict:
    """Build, simulate and write the outputs of one experiment; return its metrics.

    Raises :class:`~rhonn_mj.runners.exit_status.SettingError` for a bad setting (before
    any step and any file). SIGTERM and Ctrl-C stop the loop; what was recorded is written
    with ``status: "interrupted"`` and the interrupt is re-raised; any other exception
    during the run likewise with ``status: "error"``.
    """
    with terminate_as_interrupt():
        try:
            setup = build(cfg)
        except (ValueError, TypeError, OmegaConfBaseException) as exc:
            raise SettingError(_setting_message(exc)) from exc
        if _fleet_set(setup.config):
            raise SettingError(
                "fleet.* is set, but a single run does not use it; run fleets with "
                "experiments/fleet.py"
            )
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        recording = _start_recording(setup, out_dir)
        hooked = recording is not None and recording.needs_hook
        try:
            result = setup.simulate(
                hook=recording if hooked else None,
                hook_every=recording.hook_every if hooked else 1,  # a frame, or a stretch
                out=recording.out if recording is not None else None,
            )
        except BaseException:
            if recording is not None:
                recording.close()
            raise
        metrics = compute_metrics(
            result,
            t_start=setup.config.metrics.t_start,
            sim_time_s=float(result.time[-1] + setup.config.sim.control_period)
            if result.time.size
            else 0.0,
            **setup.config.metrics.verdict(),
        )
        try:
            _write_outputs(result, metrics, out_dir, recording)
        except BaseException as exc:
            if result.error is not None:  # the run's own failure is the one to report
                raise result.error from exc
            raise
        if not quiet:
            print(f"{setup.config.name}: {setup.config.plant.name}, {Path(out_dir).resolve()}")
            print(format_summary(metrics))
        if result.error is not None:  # written what it recorded; now report the failure
            raise result.error
        return metrics
