"""How a run gets recorded: after the loop (file mode) or from a separate process (live).

Two loop hooks for :func:`rhonn_mj.sim.loop.simulate`, both with ``finish(result, metrics)``
and ``close()``; :func:`open_recording` picks one from ``recording.mode``:

- :class:`FileRecording` (``file``): the hook only captures 3D scene frames; the whole
  recording is written after the loop with :func:`rhonn_mj.recording.recorder.record`. Nothing of
  Rerun runs during the loop.
- :class:`StreamingRecording` (``spawn``, ``connect``): the loop writes its record into
  arrays in shared memory; the hook captures a scene frame and publishes how many rows
  are valid. A worker process attaches to the same memory and streams chunks with a
  :class:`rhonn_mj.recording.recorder.Recorder` as the rows arrive, then logs the truth f and g,
  the events and the metrics. If the control process dies, the worker closes the
  recording with what it has.

Why: on these machines (two hardware threads) Rerun's conversion of a chunk costs about
50-80 ns per entity and row while holding the GIL, and any concurrent work slows the
loop; measured with ``experiments/bench.py``: recording from the loop hook in-process
added 35-59 % to the 20 000-step loop, a worker process streaming at 30 Hz about 15 %,
and file mode as here about 3 % (the scene capture) plus the write after the loop.
"""

from __future__ import annotations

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

__all__ = ["FileRecording", "StreamingRecording", "open_recording"]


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
        kwargs.pop("steps_per_frame", None)  # frames are captured live, by the hook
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

    Attributes
    ----------
    out : the arrays :func:`rhonn_mj.sim.loop.simulate` fills (``out=``), in shared memory

    The worker is ``python -m rhonn_mj.recording.streaming``: a fresh interpreter that imports only
    numpy and the recorder (about 0.5 s to start, against 1.3 s for a multiprocessing
    ``spawn`` child, which re-imports the caller's main module). It gets its settings
    and, at the end, the run's last facts through its stdin; EOF on stdin (the control
    process died) makes it close the recording with what it has.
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
            self._start_worker(env, config, rho, signals, name, geometry)
        except BaseException:
            self.close()
            raise

    def _start_worker(self, env, config, rho, signals, name, geometry) -> None:
        self._process = subprocess.Popen(
            [sys.executable, "-m", "rhonn_mj.recording.streaming"], stdin=subprocess.PIPE, env=env
        )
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
        """The loop hook: capture a scene frame, publish the number of valid rows."""
        if self.scene is not None:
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
        _send(
            self._process.stdin,
            {
                "rows": len(result.time),
                "f_true": np.asarray(result.f_true),
                "g_true": np.asarray(result.g_true),
                "status": result.status,
                "diverged_at": result.diverged_at,
                "metrics": dict(metrics or {}),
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
            if self.scene is not None:  # leave the scene with private copies
                for key in ("times", "positions", "quaternions"):
                    setattr(self.scene, key, np.array(getattr(self.scene, key)))
            self._counters = None
            for shm in self._shm:
                shm.close()
                shm.unlink()
            self._shm = []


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
    # Ctrl-C goes to the whole process group: the control process handles it and closes
    # our stdin, and then this worker finishes the recording with what it has.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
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
        rec.update(data, int(counters[0]), scene=scene)
    if end is None:  # the control process went away: keep what arrived
        end = {"rows": int(counters[0]), "status": "interrupted", "metrics": {}}
    n = end["rows"]
    done = {key: value[:n] for key, value in data.items()}
    if "f_true" in end:
        done["f_true"], done["g_true"] = end["f_true"], end["g_true"]
    rec.update(done, n, force=True, scene=scene)
    if "f_true" in done:
        rec.log_truth_dynamics(done)
    rec.log_events(done, n, n, status=end["status"], diverged_at=end.get("diverged_at"))
    rec.finish(end["metrics"])
    del data, done, scene, arrays, counters
    for shm in handles:
        shm.close()


if __name__ == "__main__":
    _worker()
