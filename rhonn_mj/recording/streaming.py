"""How a run gets recorded: after the loop (file mode) or from a separate process (live).

Two loop hooks for :func:`rhonn_mj.sim.loop.simulate`, both with ``finish(result, metrics)``
and ``close()``; :func:`open_recording` picks one from ``recording.mode``:

- :class:`FileRecording` (``file``): the hook only captures 3D scene frames; the whole
  recording is written after the loop with :func:`rhonn_mj.recording.recorder.record`. Nothing of
  Rerun runs during the loop.
- :class:`StreamingRecording` (``spawn``, ``connect``): the loop writes its record into
  arrays in shared memory; the hook publishes how many rows are valid. A worker process
  attaches to the same memory and streams chunks with a
  :class:`rhonn_mj.recording.recorder.Recorder` as the rows arrive, then logs the truth f and g,
  the events and the metrics. If the control process dies, the worker closes the
  recording with what it has. For a one-joint model (a replayable scene) the worker also
  computes the scene's frames from the recorded angle as the rows arrive (the frames
  file mode replays after the loop, equal to the hook's), so the loop stops only every
  :data:`STRETCH_STEPS` steps (a few ms to a few tens of ms of wall time) instead of at
  every frame; otherwise the hook captures a frame every ``steps_per_frame`` steps.

Why: on these machines (two hardware threads) Rerun's conversion of a chunk costs about
50-80 ns per entity and row while holding the GIL, and any concurrent work slows the
loop; measured with ``experiments/bench.py``: recording from the loop hook in-process
added 35-59 % to the 20 000-step loop, a worker process streaming at 30 Hz about 15 %,
and file mode as here about 3 % (the scene capture) plus the write after the loop.
Once the loop was compiled (3x faster), stopping it at every scene frame (50 Hz of
simulated time) cost more than the loop itself in connect mode: about 14 us a stop and
2.5 us a capture against 33 ms for the 20 000-step loop of 1000 frames; hence the
stretches and the worker's replay.
"""

from __future__ import annotations

import copy
import os
import pickle
import select
import signal
import struct
import subprocess
import sys
import time as _time
from collections.abc import Mapping
from dataclasses import dataclass
from multiprocessing import resource_tracker, shared_memory
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["STRETCH_STEPS", "FileRecording", "StreamingRecording", "open_recording"]

#: Control steps between two hook calls of a streaming run whose scene the worker replays
#: (rounded down to a multiple of the frame interval): about 14 ms of the compiled arm
#: loop, 24 ms of the rig's, 0.2 s of a Python loop; the worker sends at most 30 chunks a
#: second, so the live viewer still updates several times a second.
STRETCH_STEPS = 8192

#: The stop signals a process group gets (Ctrl-C, a group's SIGTERM, a closed terminal):
#: the recorder worker ignores them and is stopped by its control process.
_STOPS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


@dataclass
class _ArraySpec:
    name: str
    shape: tuple[int, ...]
    dtype: str
    shm: str


def _attach(spec: _ArraySpec) -> tuple[shared_memory.SharedMemory, np.ndarray]:
    """Attach to the control process's block; it stays the owner (it unlinks it)."""
    shm = shared_memory.SharedMemory(name=spec.shm)
    resource_tracker.unregister(shm._name, "shared_memory")  # noqa: SLF001 (Python < 3.13)
    return shm, np.ndarray(spec.shape, dtype=spec.dtype, buffer=shm.buf)


class FileRecording:
    """Loop hook for file mode: capture scene frames; write the recording after the loop.

    Parameters are those of :class:`StreamingRecording`, less the inputs.
    """

    out = None  # the loop allocates its own arrays

    def __init__(
        self,
        *,
        recorder: Mapping[str, Any],
        config: Any,
        name: str,
        scene: Any = None,
        steps_per_frame: int = 1,
    ) -> None:
        self.recorder, self.config, self.name, self.scene = dict(recorder), config, name, scene
        self.steps_per_frame = int(steps_per_frame)
        if scene is not None:
            scene.capture()  # the initial pose

    @property
    def needs_hook(self) -> bool:
        """False when the scene's frames follow from the recorded angle after the loop
        (:meth:`rhonn_mj.plant.scene.SceneCapture.replay`): the loop then runs without
        stopping every frame for this hook."""
        return self.scene is not None and not getattr(self.scene, "replayable", False)

    @property
    def hook_every(self) -> int:
        """The steps between two calls of the hook: one per scene frame."""
        return self.steps_per_frame

    def __call__(self, stop: int) -> None:
        if self.scene is not None:
            self.scene.capture()

    def finish(self, result: Any, metrics: Mapping[str, Any] | None = None) -> Path | None:
        """Write the whole recording of ``result``; returns the .rrd path."""
        from rhonn_mj.recording.recorder import record  # rerun is imported only when recording

        if self.scene is not None and not self.needs_hook and self.scene.count <= 1:
            self.scene.replay(result.x_true[:, 0], result.time, self.steps_per_frame)
        kwargs = {k: v for k, v in self.recorder.items() if k in ("mode", "path", "address")}
        return record(
            result,
            config=self.config,
            metrics=metrics,
            recording_name=self.name,
            scene=self.scene,
            **kwargs,
        )

    def close(self) -> None:
        pass


def open_recording(mode: str, **kwargs) -> FileRecording | StreamingRecording:
    """The recording hook for ``recording.mode`` (file, spawn or connect)."""
    if mode == "file":
        keep = ("recorder", "config", "name", "scene", "steps_per_frame")
        return FileRecording(**{k: v for k, v in kwargs.items() if k in keep})
    if mode in ("spawn", "connect"):
        return StreamingRecording(**kwargs)
    raise ValueError(f"recording.mode must be file, spawn or connect here; got {mode!r}")


class _SceneView:
    """The scene frames as the recorder reads them (SceneCapture-like), in shared memory."""

    def __init__(self, times, positions, quaternions, counters) -> None:
        self.times, self.positions, self.quaternions = times, positions, quaternions
        self._counters = counters

    @property
    def count(self) -> int:
        return int(self._counters[1])


class StreamingRecording:
    needs_hook = True  # the worker streams the rows as the hook publishes them

    """Loop hook that hands the run to a streaming recorder process (module docstring).

    Parameters
    ----------
    recorder : keyword arguments of :class:`rhonn_mj.recording.recorder.Recorder` (mode, path, ...)
    config : the resolved config, logged at ``/run/config``
    rho, name : relative degree and run name
    time, reference, disturbance : the run's inputs, (N,), (N, rho + 1), (N,)
    signals : the controller's signals (the columns of its ``outputs``)
    scene : a :class:`rhonn_mj.plant.scene.SceneCapture` or None; its frame arrays are moved to
        shared memory
    steps_per_frame : control steps between two scene frames; given, and the scene
        replayable, the worker replays the frames from the recorded angle and the hook
        is needed only every :attr:`hook_every` steps (a stretch); None: the hook
        captures a frame at every call (call it every frame)

    Attributes
    ----------
    out : the arrays :func:`rhonn_mj.sim.loop.simulate` fills (``out=``), in shared memory
    hook_every : the steps between two calls of the hook the loop should make

    The worker is ``python -m rhonn_mj.recording.streaming``: a fresh interpreter that
    imports numpy and the recorder (and mujoco, for a replayed scene; about 0.5 s to
    start, against 1.3 s for a multiprocessing ``spawn`` child, which re-imports the
    caller's main module). It gets its settings and, at the end, the run's last facts
    through its stdin; EOF on stdin (the control process died) makes it close the
    recording with what it has.
    """

    def __init__(
        self,
        *,
        recorder: Mapping[str, Any],
        config: Any,
        rho: int,
        name: str,
        time: np.ndarray,
        reference: np.ndarray,
        disturbance: np.ndarray,
        signals: Any,
        scene: Any = None,
        steps_per_frame: int | None = None,
    ) -> None:
        n = time.shape[0]
        self._shm: list[shared_memory.SharedMemory] = []
        self._specs: list[_ArraySpec] = []
        # valid rows, valid scene frames, worker ready
        self._counters = self._shared("counters", (3,))
        self._counters[:] = 0
        arrays = {}
        for key, shape in [
            ("time", (n,)),
            ("reference", reference.shape),
            ("disturbance", (n,)),
            ("y", (n,)),
            ("x_true", (n, rho)),
            ("outputs", (n, len(signals))),
        ]:
            arrays[key] = self._shared(key, shape)
        arrays["time"][:] = time
        arrays["reference"][:] = reference
        arrays["disturbance"][:] = disturbance
        self.out = {key: arrays[key] for key in ("y", "x_true", "outputs")}

        self.scene = scene
        self._replay = bool(
            scene is not None and steps_per_frame and getattr(scene, "replayable", False)
        )
        every = int(steps_per_frame or 1)
        self.hook_every = max(every, STRETCH_STEPS // every * every) if self._replay else every
        geometry = None
        if scene is not None:
            scene.times = self._shared("scene_times", scene.times.shape, fill=scene.times)
            scene.positions = self._shared("scene_positions", scene.positions.shape)
            scene.quaternions = self._shared("scene_quaternions", scene.quaternions.shape)
            scene.capture()  # the initial pose
            self._counters[1] = scene.count
            geometry = scene.geometry
        self.recorder = dict(recorder)
        package_root = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [package_root, env.get("PYTHONPATH")]))
        try:
            replay = None
            if self._replay:  # the scene less its frames and data: its model, its bodies
                shell = copy.copy(scene)
                shell.data = None
                shell.times = shell.positions = shell.quaternions = np.empty(0)
                replay = dict(scene=shell, every=every)
            self._start_worker(env, config, rho, signals, name, geometry, replay)
        except BaseException:
            self.close()
            raise

    def _start_worker(self, env, config, rho, signals, name, geometry, replay) -> None:
        # the worker starts with the stop signals blocked (it ignores them, _worker)
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, _STOPS)
        try:
            self._process = subprocess.Popen(
                [sys.executable, "-m", "rhonn_mj.recording.streaming"],
                stdin=subprocess.PIPE,
                env=env,
            )
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        _send(
            self._process.stdin,
            {
                "recorder": self.recorder,
                "config": config,
                "rho": rho,
                "signals": [s.as_dict() for s in signals],
                "name": name,
                "specs": self._specs,
                "geometry": geometry,
                "replay": replay,  # the worker replays the scene's frames
            },
        )
        self._wait_ready(timeout_s=60.0)

    def _wait_ready(self, timeout_s: float) -> None:
        """Wait until the worker has started its recording, so the loop starts after the
        worker's start-up (an interpreter importing rerun) and not during it."""
        deadline = _time.monotonic() + timeout_s
        while self._counters[2] == 0:
            if self._process.poll() is not None:
                raise RuntimeError(
                    f"the recorder process exited at start (code {self._process.returncode})"
                )
            if _time.monotonic() > deadline:
                raise RuntimeError(f"the recorder process did not start in {timeout_s} s")
            _time.sleep(0.005)

    def _shared(self, key: str, shape: tuple[int, ...], fill: np.ndarray | None = None):
        nbytes = max(1, int(np.prod(shape)) * 8)
        shm = shared_memory.SharedMemory(create=True, size=nbytes)
        self._shm.append(shm)
        self._specs.append(_ArraySpec(key, tuple(shape), "float64", shm.name))
        array = np.ndarray(shape, dtype=np.float64, buffer=shm.buf)
        if fill is not None:
            array[:] = fill
        return array

    def __call__(self, stop: int) -> None:
        """The loop hook: capture a scene frame (unless the worker replays them), publish
        the number of valid rows."""
        if self.scene is not None and not self._replay:
            self.scene.capture()
            self._counters[1] = self.scene.count
        self._counters[0] = stop

    def finish(
        self, result: Any, metrics: Mapping[str, Any] | None = None, *, timeout_s: float = 120.0
    ) -> Path | None:
        """Send the run's end (truth f and g, status, metrics), wait for the worker, clean up.

        Returns the .rrd path in file mode. Raises RuntimeError if the worker failed.
        """
        self._counters[0] = len(result.time)
        try:
            try:
                self._send_end(result, metrics)
            except BrokenPipeError:
                code = self._process.wait()
                raise RuntimeError(f"the recorder process exited early (code {code})") from None
            self._process.stdin.close()
            try:
                code = self._process.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
                raise RuntimeError(
                    f"the recorder process did not finish in {timeout_s} s"
                ) from None
            if code != 0:
                raise RuntimeError(f"the recorder process failed (exit code {code})")
        finally:
            self.close()
        path = self.recorder.get("path")
        return Path(path) if self.recorder.get("mode") == "file" and path else None

    def _send_end(self, result: Any, metrics: Mapping[str, Any] | None) -> None:
        last = None
        if self._replay:  # the simulation's end pose, as capture() after the last step
            probe = copy.copy(self.scene)  # the same model and data, its own frame arrays
            probe.times, probe.count = np.empty(1), 0
            probe.positions = np.empty((1, *self.scene.positions.shape[1:]))
            probe.quaternions = np.empty((1, *self.scene.quaternions.shape[1:]))
            probe.capture()
            last = (probe.times[0], probe.positions[0], probe.quaternions[0])
        _send(
            self._process.stdin,
            {
                "rows": len(result.time),
                "f_true": np.asarray(result.f_true),
                "g_true": np.asarray(result.g_true),
                "status": result.status,
                "diverged_at": result.diverged_at,
                "metrics": dict(metrics or {}),
                "scene_end": last,
            },
        )

    def close(self, timeout_s: float = 60.0) -> None:
        """Release the shared memory; a worker still running closes with what it has."""
        self.out = None
        try:
            process = getattr(self, "_process", None)
            if process is not None and process.stdin and not process.stdin.closed:
                try:
                    process.stdin.close()  # EOF: the worker finishes with the rows it has
                except BrokenPipeError:
                    pass
                try:
                    process.wait(timeout_s)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait()
        finally:
            if self._replay and self._counters is not None:  # the frames the worker wrote
                self.scene.count = int(self._counters[1])
            if self.scene is not None:  # leave the scene with private copies
                for key in ("times", "positions", "quaternions"):
                    setattr(self.scene, key, np.array(getattr(self.scene, key)))
            self._counters = None
            for shm in self._shm:
                shm.close()
                shm.unlink()
            self._shm = []


class _Replay:
    """The worker's replay of a one-joint scene into the shared frame arrays: the frames
    of rows ``every, 2 every, ...`` as they arrive, as file mode replays them after the
    loop (:meth:`rhonn_mj.plant.scene.SceneCapture.replay`), then the end pose."""

    def __init__(self, spec: Mapping[str, Any], view: _SceneView, counters) -> None:
        self.scene = spec["scene"]  # the control process's SceneCapture, less its arrays
        self.scene.detach()  # its own MjData, at time 0: capture() is a no-op
        self.scene.times, self.scene.positions = view.times, view.positions
        self.scene.quaternions = view.quaternions
        self.scene.count = int(counters[1])  # the initial pose, captured by the control process
        self.every, self.counters = int(spec["every"]), counters
        self.done = 0  # rows replayed: frames of rows < done are in

    def extend(self, x_true: np.ndarray, times: np.ndarray, rows: int, last=None) -> None:
        """Append the frames of the rows ``< rows`` not yet replayed; ``last``: the
        simulation's end pose ``(time, positions, quaternions)``, appended after them."""
        # the last row replayed (0: the initial pose); replay() starts at start + every
        start = max(0, (self.done - 1) // self.every * self.every)
        if rows > start + self.every:
            self.scene.replay(x_true[start:rows, 0], times[start:rows], self.every)
            self.done = rows
        s = self.scene
        if last is not None:
            t, positions, quaternions = last
            k = s.count
            if k < s.times.size and not (k and t <= s.times[k - 1]):
                s.times[k], s.positions[k], s.quaternions[k] = t, positions, quaternions
                s.count = k + 1
        self.counters[1] = s.count


def _send(pipe, message: Any) -> None:
    payload = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    pipe.write(struct.pack("<Q", len(payload)) + payload)
    pipe.flush()


def _read_exactly(fd: int, n: int) -> bytes | None:
    chunks, left = [], n
    while left:
        chunk = os.read(fd, left)
        if not chunk:
            return None  # EOF
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


def _recv(fd: int) -> Any:
    """The next message on file descriptor ``fd``, or None at EOF."""
    header = _read_exactly(fd, 8)
    if header is None:
        return None
    payload = _read_exactly(fd, struct.unpack("<Q", header)[0])
    return None if payload is None else pickle.loads(payload)


def _worker(fd: int = 0) -> None:
    """``python -m rhonn_mj.recording.streaming``: stream rows as they come, then finish."""
    os.nice(10)  # best effort: the control loop has the CPU first
    # Ctrl-C, a SIGTERM to the process group (a scheduler's, ``kill -- -PGID``) and a
    # closed terminal's SIGHUP reach this worker too: the control process handles them and
    # closes our stdin, and then this worker finishes the recording with what it has. (A
    # worker killed by them would leave the run's status to say "error".)
    # It starts with them blocked (by its parent), so none kills it before it ignores
    # them: ignored now, then unblocked.
    for sig in _STOPS:
        signal.signal(sig, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOPS)
    from rhonn_mj.recording.recorder import Recorder  # rerun is imported here, in the worker only
    from rhonn_mj.sim.protocols import signals_from_dicts

    setup = _recv(fd)
    if setup is None:
        return
    handles, arrays = [], {}
    for spec in setup["specs"]:
        shm, array = _attach(spec)
        handles.append(shm)
        arrays[spec.name] = array
    counters = arrays["counters"]
    data = {
        key: arrays[key] for key in ("time", "reference", "y", "x_true", "disturbance", "outputs")
    }
    scene = None
    if setup["geometry"] is not None:
        scene = _SceneView(
            arrays["scene_times"], arrays["scene_positions"], arrays["scene_quaternions"], counters
        )

    replay = None
    if setup.get("replay") is not None:
        replay = _Replay(setup["replay"], scene, counters)

    rec = Recorder(**setup["recorder"])
    rec.start(
        setup["config"],
        rho=setup["rho"],
        signals=signals_from_dicts(setup["signals"]),
        recording_name=setup["name"],
    )
    if scene is not None:
        rec.log_scene(setup["geometry"])
    counters[2] = 1  # ready
    period = max(rec.min_interval_s, 1.0 / 30.0)
    while True:
        ready, _, _ = select.select([fd], [], [], period)
        if ready:
            end = _recv(fd)
            break
        rows = int(counters[0])
        if replay is not None:
            replay.extend(data["x_true"], data["time"], rows)
        rec.update(data, rows, scene=scene)
    if end is None:  # the control process went away: keep what arrived
        end = {"rows": int(counters[0]), "status": "interrupted", "metrics": {}}
    n = end["rows"]
    if replay is not None:
        replay.extend(data["x_true"], data["time"], n, last=end.get("scene_end"))
    done = {key: value[:n] for key, value in data.items()}
    if "f_true" in end:
        done["f_true"], done["g_true"] = end["f_true"], end["g_true"]
    rec.update(done, n, force=True, scene=scene)
    if scene is not None:  # frames the rows did not bring (the end pose of a replayed scene)
        rec.log_scene_frames(scene)
    if "f_true" in done:
        rec.log_truth_dynamics(done)
    rec.log_events(done, n, n, status=end["status"], diverged_at=end.get("diverged_at"))
    rec.finish(end["metrics"])
    del data, done, scene, arrays, counters
    for shm in handles:
        shm.close()


if __name__ == "__main__":
    _worker()
