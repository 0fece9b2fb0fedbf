"""Every stop a user or a scheduler sends ends with the files recorded and a true status
(issue 18): SIGINT to the process group (Ctrl-C in a terminal), SIGTERM, SIGHUP, a killed
job process; single runs and sweeps with the parallel launchers (joblib, submitit_local).

The sweep cases start experiments/run.py in a session of its own, so a signal to its
process group reaches its workers as a terminal's Ctrl-C does, and never pytest.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time

import pytest
from conftest import ROOT, compose_config

from rhonn_mj.files import CLAIM_FILE
from rhonn_mj.plant.mujoco_plant import MujocoPlant
from rhonn_mj.runners.experiment import run
from rhonn_mj.sim.result import Result

SHORT = ("sim.duration=0.5", "metrics.t_start=0.1")


def _status(directory):
    return json.loads((directory / "metrics.json").read_text())["status"]


def _start(*args: str, cwd) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, str(ROOT / "experiments/run.py"), *args],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def _claimed(directory, proc, timeout=120.0) -> int:
    """Wait until ``directory`` is claimed by a running job; return the job's pid."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            return int((directory / CLAIM_FILE).read_text().split()[1])
        except (OSError, IndexError, ValueError):
            time.sleep(0.1)
    raise AssertionError(f"{directory} was never claimed: {proc.communicate()[1][-2000:]}")


def _group_gone(pgid, timeout=10.0) -> bool:
    """Whether every process of the sweep's session has ended (no orphaned worker)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.1)
    return False


def _stop_a_parallel_sweep(tmp_path, launcher, send):
    """A sweep of two long jobs run at once; ``send(proc)`` the stop once both are in
    their loop; return (exit status, stderr, elapsed s, sweep dir)."""
    sweep = tmp_path / "sweep"
    args = ["hydra.launcher.n_jobs=2"] if launcher == "joblib" else []
    proc = _start(
        "-m",
        "sim.duration=2000,2001",
        "metrics.t_start=0",
        "recording=off",
        f"hydra/launcher={launcher}",
        *args,
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
    )
    try:
        for job in ("0", "1"):
            _claimed(sweep / job, proc)
        time.sleep(4.0)  # into the loops (a 2000 s horizon runs for 10 s or more)
        assert proc.poll() is None
        start = time.monotonic()
        send(proc)
        _, err = proc.communicate(timeout=60)
        elapsed = time.monotonic() - start
        assert _group_gone(proc.pid), "a worker outlived its sweep"
    finally:
        if proc.poll() is None or not _group_gone(proc.pid, 0.1):
            os.killpg(proc.pid, signal.SIGKILL)
    return proc.returncode, err, elapsed, sweep


def _ctrl_c(proc):
    os.killpg(proc.pid, signal.SIGINT)


def _sigterm_main(proc):
    proc.send_signal(signal.SIGTERM)


@pytest.mark.slow
@pytest.mark.parametrize(
    "launcher, send",
    [("joblib", _ctrl_c), ("joblib", _sigterm_main), ("submitit_local", _sigterm_main)],
    ids=["joblib-ctrl-c", "joblib-sigterm", "submitit_local-sigterm"],
)
def test_a_stopped_parallel_sweep_keeps_its_running_jobs(tmp_path, launcher, send):
    """Joblib's Parallel killed its workers at once on Ctrl-C (their dirs held only
    .hydra/ and run.log while the sweep said their files say interrupted); SIGTERM to
    the sweep's process left them running."""
    code, err, elapsed, sweep = _stop_a_parallel_sweep(tmp_path, launcher, send)
    assert code == 130, err
    assert "Traceback" not in err and err.strip().splitlines()[-1].startswith("interrupted:")
    for job in ("0", "1"):
        assert _status(sweep / job) == "interrupted", err
        assert Result.load_npz(sweep / job / "trajectory.npz").time.size > 0
    assert elapsed < 10.0, elapsed


@pytest.mark.slow
def test_ctrl_c_on_a_basic_sweep_names_the_job_and_what_it_kept(tmp_path):
    """The last line said the job's files say interrupted without reading them."""
    sweep = tmp_path / "sweep"
    proc = _start(
        "-m",
        "sim.duration=2000,3",
        "metrics.t_start=0",
        "recording=off",
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
    )
    _claimed(sweep / "0", proc)
    time.sleep(4.0)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    last = err.strip().splitlines()[-1]
    assert "job #0" in last and "says status interrupted (trajectory.npz)" in last, err
    assert not (sweep / "1").exists()


@pytest.mark.slow
@pytest.mark.parametrize("launcher", ["joblib", "submitit_local"])
def test_sigterm_to_one_job_stops_that_job_only(tmp_path, launcher):
    """The job's interrupt reached the sweep's process as the job's exception: joblib
    then killed the other workers (their runs lost), submitit reported a failed job."""
    sweep = tmp_path / "sweep"
    args = ["hydra.launcher.n_jobs=2"] if launcher == "joblib" else []
    proc = _start(
        "-m",
        "sim.duration=2000,1500",
        "metrics.t_start=0",
        "recording=off",
        f"hydra/launcher={launcher}",
        *args,
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
    )
    try:
        pid = _claimed(sweep / "0", proc)
        _claimed(sweep / "1", proc)
        time.sleep(4.0)  # into the loops; job 1 runs on for several seconds
        os.kill(pid, signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    assert _status(sweep / "0") == "interrupted" and _status(sweep / "1") == "ok"
    assert "#0 interrupted" in err


def _kill_one_job(tmp_path, launcher):
    sweep = tmp_path / "sweep"
    args = ["hydra.launcher.n_jobs=2"] if launcher == "joblib" else []
    proc = _start(
        "-m",
        "sim.duration=2000,2001",
        "metrics.t_start=0",
        "recording=off",
        f"hydra/launcher={launcher}",
        *args,
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
    )
    try:
        pid = _claimed(sweep / "1", proc)
        _claimed(sweep / "0", proc)
        time.sleep(2.0)
        os.kill(pid, signal.SIGKILL)
        _, err = proc.communicate(timeout=60)
        assert _group_gone(proc.pid), "a worker outlived its sweep"
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    return proc.returncode, err, sweep


@pytest.mark.slow
@pytest.mark.parametrize("launcher", ["joblib", "submitit_local"])
def test_a_killed_job_is_named_on_one_line(tmp_path, launcher):
    """It ended the sweep with the launcher's 35-71 line traceback naming no job."""
    code, err, sweep = _kill_one_job(tmp_path, launcher)
    assert code == 3, err
    assert "Traceback" not in err, err
    (line,) = [s for s in err.splitlines() if s.startswith("error:")]
    assert "#1 " in line and "sim.duration=2001" in line and "died" in line
    status = json.loads((sweep / "1" / ".hydra/job_status.json").read_text())
    assert status["status"] == "error" and not (sweep / "1" / "metrics.json").exists()


def _run_in_loop(tmp_path, out, *args: str) -> subprocess.Popen:
    proc = _start(
        "sim.duration=5000", "metrics.t_start=0", f"hydra.run.dir={out}", *args, cwd=tmp_path
    )
    _claimed(out, proc)
    time.sleep(5.0)
    assert proc.poll() is None
    return proc


@pytest.mark.slow
def test_sighup_stops_a_run_as_sigterm_does(tmp_path):
    """A closed terminal's SIGHUP killed the run with nothing written."""
    out = tmp_path / "run"
    proc = _run_in_loop(tmp_path, out, "recording=off")
    proc.send_signal(signal.SIGHUP)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "interrupted" and "SIGHUP" in metrics["error"]
    assert Result.load_npz(out / "trajectory.npz").time.size == metrics["control_steps"]


@pytest.mark.slow
def test_sigterm_to_the_process_group_in_connect_mode_says_interrupted(tmp_path):
    """The group's SIGTERM killed the recorder worker: metrics.json said error, the exit
    was 130 and the line said interrupted."""
    import rerun as rr

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    server = rr.RecordingStream("rhonn_mj_test_server")
    address = server.serve_grpc(grpc_port=port)
    out = tmp_path / "run"
    try:
        proc = _run_in_loop(tmp_path, out, "recording=connect", f"recording.address={address}")
        os.killpg(proc.pid, signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        server.disconnect()
    assert proc.returncode == 130, err
    assert _status(out) == "interrupted", err
    assert "says status interrupted" in err.strip().splitlines()[-1]


def _signal_self(sig=signal.SIGTERM):
    os.kill(os.getpid(), sig)


def test_a_second_stop_signal_does_not_cut_the_writing(tmp_path, monkeypatch):
    """A scheduler's SIGTERM after a terminal's SIGINT, or a second Ctrl-C, used to
    interrupt the writing of what the first one stopped."""
    advance, calls = MujocoPlant.advance, {"n": 0}

    def stopped(self):
        calls["n"] += 1
        if calls["n"] == 200:
            _signal_self(signal.SIGINT)
        advance(self)

    save = Result.save_npz

    def save_twice_stopped(self, path):
        _signal_self()
        save(self, path)

    monkeypatch.setattr(MujocoPlant, "advance", stopped)
    monkeypatch.setattr(Result, "save_npz", save_twice_stopped)
    with pytest.raises(KeyboardInterrupt):
        run(compose_config(*SHORT, "recording=off"), out_dir=tmp_path, quiet=True)
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert m["status"] == "interrupted" and m["outputs"] == ["trajectory.npz"]
    assert 0 < Result.load_npz(tmp_path / "trajectory.npz").time.size < 500


def test_a_stop_during_the_metrics_write_leaves_them_whole(tmp_path, monkeypatch):
    """It left no metrics.json while the line said 'see metrics.json'."""
    from rhonn_mj.runners import experiment
    from rhonn_mj.runners.exit_status import what_was_written

    write = experiment.write_text

    def stopped_write(path, text):
        _signal_self()
        write(path, text)

    monkeypatch.setattr(experiment, "write_text", stopped_write)
    with pytest.raises(KeyboardInterrupt):
        run(compose_config(*SHORT, "recording=off"), out_dir=tmp_path, quiet=True)
    assert _status(tmp_path) == "ok"  # the run had ended; its files are whole
    assert "says status ok" in what_was_written(tmp_path)
    assert what_was_written(tmp_path / "none").startswith("no metrics.json was written")


def test_a_stop_during_the_recording_write_leaves_no_partial_file(tmp_path, monkeypatch):
    from rhonn_mj.recording import recorder

    def stopped(self, *args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(recorder.Recorder, "log_events", stopped)
    with pytest.raises(KeyboardInterrupt):
        run(compose_config(*SHORT), out_dir=tmp_path, quiet=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["metrics.json", "trajectory.npz"]
    assert _status(tmp_path) == "interrupted"


def test_a_stopped_run_whose_recording_then_fails_stays_interrupted(tmp_path, monkeypatch):
    """Its status said error while the exit was 130 and the line said interrupted (the
    recorder worker killed by the group's SIGTERM, or a full disk after the stop)."""
    from rhonn_mj.recording import recorder

    advance, calls = MujocoPlant.advance, {"n": 0}

    def stopped(self):
        calls["n"] += 1
        if calls["n"] == 200:
            raise KeyboardInterrupt
        advance(self)

    def failed(self, *args, **kwargs):
        raise RuntimeError("the recorder process failed (exit code -15)")

    monkeypatch.setattr(MujocoPlant, "advance", stopped)
    monkeypatch.setattr(recorder.Recorder, "finish", failed)
    with pytest.raises(KeyboardInterrupt):
        run(compose_config(*SHORT), out_dir=tmp_path, quiet=True)
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert m["status"] == "interrupted" and "recorder process failed" in m["error"]
    assert m["outputs"] == ["trajectory.npz"]
