"""Nothing lost, nothing silent: faults at chosen points of a run, sweeps, occupied dirs.

Each case checks the rule of rhonn_mj.files: after any fault the run directory holds
complete files or none, and metrics.json (written last) says what exists and how the
run ended.
"""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import ROOT, compose_config, run_script

from rhonn_mj.plant.mujoco_plant import MujocoPlant
from rhonn_mj.runners.experiment import run
from rhonn_mj.sim.result import Result

SHORT = ("sim.duration=0.5", "metrics.t_start=0.1")


def _files(directory):
    return sorted(p.name for p in directory.iterdir() if not p.name.startswith(".hydra"))


def _metrics(directory):
    return json.loads((directory / "metrics.json").read_text())


def _full_disk(*args, **kwargs):
    raise OSError(errno.ENOSPC, "No space left on device")


def test_full_disk_while_writing_the_trajectory_is_an_error_never_ok(tmp_path, monkeypatch):
    monkeypatch.setattr(Result, "save_npz", _full_disk)
    with pytest.raises(OSError, match="No space"):
        run(compose_config(*SHORT, "recording=off"), out_dir=tmp_path, quiet=True)
    m = _metrics(tmp_path)
    assert m["status"] == "error" and "No space" in m["error"] and m["outputs"] == []
    assert _files(tmp_path) == ["metrics.json"]  # no partial trajectory beside it


def test_full_disk_while_writing_the_recording(tmp_path, monkeypatch):
    from rhonn_mj.recording import recorder

    monkeypatch.setattr(recorder.Recorder, "finish", _full_disk)
    with pytest.raises(OSError):
        run(compose_config(*SHORT), out_dir=tmp_path, quiet=True)
    m = _metrics(tmp_path)
    assert m["status"] == "error" and m["outputs"] == ["trajectory.npz"]
    assert "run.rrd" not in _files(tmp_path)
    assert Result.load_npz(tmp_path / "trajectory.npz").time.size == 500


def test_interrupt_in_the_loop_keeps_what_was_recorded(tmp_path, monkeypatch):
    advance = MujocoPlant.advance
    calls = {"n": 0}

    def interrupted(self):
        calls["n"] += 1
        if calls["n"] == 200:
            raise KeyboardInterrupt
        advance(self)

    monkeypatch.setattr(MujocoPlant, "advance", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run(compose_config(*SHORT), out_dir=tmp_path, quiet=True)
    m = _metrics(tmp_path)
    assert m["status"] == "interrupted" and m["outputs"] == ["trajectory.npz", "run.rrd"]
    assert Result.load_npz(tmp_path / "trajectory.npz").time.size == 199


def test_interrupt_after_the_loop_while_the_truth_is_evaluated(tmp_path, monkeypatch):
    def interrupted(self, x_true):
        raise KeyboardInterrupt

    monkeypatch.setattr(MujocoPlant, "true_dynamics", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run(compose_config(*SHORT, "recording=off"), out_dir=tmp_path, quiet=True)
    m = _metrics(tmp_path)
    assert m["status"] == "interrupted" and m["control_steps"] == 500
    result = Result.load_npz(tmp_path / "trajectory.npz")
    assert result.time.size == 500 and np.isnan(result.f_true).all()


def test_interrupt_while_writing_leaves_complete_files_or_none(tmp_path, monkeypatch):
    def interrupted(self, path):
        open(path, "wb").write(b"half a file")
        raise KeyboardInterrupt

    monkeypatch.setattr(Result, "save_npz", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run(compose_config(*SHORT, "recording=off"), out_dir=tmp_path, quiet=True)
    assert _files(tmp_path) == ["metrics.json"]
    m = _metrics(tmp_path)
    assert m["status"] == "interrupted" and m["outputs"] == []


def _sigterm_inside_the_loop(tmp_path, out, *args: str) -> tuple[int, str]:
    """Start run.py with ``args``, SIGTERM it 3 s after ``out`` appears (inside the loop:
    5e6 steps take about 25 s); return its exit status and stderr."""
    proc = subprocess.Popen(
        [sys.executable, str(ROOT / "experiments/run.py"), *args, "recording=off"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 60
    while not out.exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(3.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    return proc.returncode, err


def test_sigterm_stops_the_run_and_keeps_it(tmp_path):
    out = tmp_path / "run"
    code, err = _sigterm_inside_the_loop(
        tmp_path, out, "sim.duration=5000", "metrics.t_start=0", f"hydra.run.dir={out}"
    )
    assert code == 130, err
    m = _metrics(out)
    assert m["status"] == "interrupted" and "SIGTERM" in m["error"]
    rows = Result.load_npz(out / "trajectory.npz").time.size
    assert 0 < rows < 5_000_000 and rows == m["control_steps"]


def test_sigterm_stops_a_sweep_with_one_line_and_keeps_the_job(tmp_path):
    sweep = tmp_path / "sweep"
    code, err = _sigterm_inside_the_loop(
        tmp_path,
        sweep / "0",
        "-m",
        "sim.duration=5000,0.1",
        "metrics.t_start=0",
        f"hydra.sweep.dir={sweep}",
    )
    assert code == 130, err
    assert "Traceback" not in err and err.strip().splitlines()[-1].startswith("interrupted:")
    assert _metrics(sweep / "0")["status"] == "interrupted"
    assert not (sweep / "1").exists()  # the sweep stopped


def test_a_diverging_job_does_not_stop_the_sweep(tmp_path):
    sweep = tmp_path / "sweep"
    proc = run_script(
        "run.py",
        "-m",
        "metrics.divergence_bound=1e-9,10",
        *SHORT,
        "recording=off",
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
    )
    assert proc.returncode == 1, proc.stderr
    assert "1 job(s) did not end ok" in proc.stderr and "diverged" in proc.stderr
    assert _metrics(sweep / "0")["status"] == "diverged"
    assert 0 < _metrics(sweep / "0")["diverged_at"] <= 0.002  # y_d - x1 = 0 at t = 0 only
    assert _metrics(sweep / "1")["status"] == "ok"


def test_a_bad_setting_is_a_short_message_and_exit_status_2(tmp_path):
    proc = run_script(
        "run.py", "controller.gamma1=-1", f"hydra.run.dir={tmp_path / 'r'}", cwd=tmp_path
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith("error: controller.gamma1 must be a finite number >= 0")
    assert "Traceback" not in proc.stderr and not (tmp_path / "r" / "metrics.json").exists()
    env = dict(os.environ, HYDRA_FULL_ERROR="1")
    full = subprocess.run(
        [
            sys.executable,
            str(ROOT / "experiments/run.py"),
            "controller.gamma1=-1",
            f"hydra.run.dir={tmp_path / 'r2'}",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert "Traceback" in full.stderr


def test_an_occupied_output_directory_is_refused_unless_overwrite(tmp_path):
    out = tmp_path / "r"
    first = run_script(
        "run.py", *SHORT, "recording=off", "seed=1", f"hydra.run.dir={out}", cwd=tmp_path
    )
    assert first.returncode == 0, first.stderr
    before = (out / "metrics.json").read_text(), (out / ".hydra/config.yaml").read_text()
    again = run_script(
        "run.py", *SHORT, "recording=off", "seed=2", f"hydra.run.dir={out}", cwd=tmp_path
    )
    assert again.returncode == 2 and "already holds a run" in again.stderr
    after = (out / "metrics.json").read_text(), (out / ".hydra/config.yaml").read_text()
    assert after == before  # neither the results nor their config were touched
    forced = run_script(
        "run.py",
        *SHORT,
        "recording=off",
        "seed=2",
        "overwrite=true",
        f"hydra.run.dir={out}",
        cwd=tmp_path,
    )
    assert forced.returncode == 0, forced.stderr
    assert "seed: 2" in (out / ".hydra/config.yaml").read_text()


@pytest.mark.parametrize(
    ("override", "match"),
    [
        ("plant=mjcf", r"plant.mjcf is mandatory"),
        ("reference.amplitude=nan", r"reference.amplitude must be a finite number"),
        ("controller.supervisor.a=inf", r"controller.supervisor.a must be a finite number"),
        ("seed=-1", r"seed must be >= 0"),
        ("sim.duration=1e9", r"sim.duration: the record of .* GiB"),
        ("sensor.delay=10000", r"sensor.delay .* shorter than the horizon"),
        ("fleet.nsim=3", r"fleet.\* is set, but a single run does not use it"),
        ("disturbance.gust_period=3", r"disturbance.gust_period is set, but disturbance.kind"),
        ("metrics.divergence_bound=0", r"metrics.divergence_bound must be > 0"),
        ("controller.kind=nope", r"unknown controller 'nope'; known: rhonn"),
    ],
)
def test_bad_settings_are_named_before_any_step(tmp_path, override, match):
    from rhonn_mj.runners.exit_status import SettingError

    with pytest.raises(SettingError, match=match):
        run(compose_config(override, "recording=off"), out_dir=tmp_path, quiet=True)
    assert not any(tmp_path.iterdir())  # nothing written
