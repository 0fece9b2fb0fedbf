"""A directory is owned for the whole life of the run writing into it (issue 18), and a
recording stays inside its run.

A second writer into a directory that a live run, sweep or job claims is refused with
one line and exit 2, with or without ``overwrite=true``, and the first run's files are
its own; a claim left by a killed process is taken over.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest
from conftest import ROOT, run_script

from rhonn_mj.files import CLAIM_FILE, DirectoryInUse, claim_directory, release_directory

LONG = ("experiment=paper_sim1", "sim.duration=2000", "metrics.t_start=1", "recording=off")
SHORT = ("experiment=paper_sim2", "sim.duration=1", "metrics.t_start=0.5", "recording=off")


def _start(*args: str, cwd) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, str(ROOT / "experiments" / "run.py"), *args],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for_claim(directory, proc, timeout=60.0):
    """Wait until ``proc`` has claimed ``directory`` (the claim file names its pid)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        path = directory / CLAIM_FILE
        if path.exists() and f"pid {proc.pid}" in path.read_text():
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    raise AssertionError("the first run never claimed its directory")


def _stop(proc) -> str:
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    return err


def test_claim_is_refused_to_a_second_process_and_dropped_when_its_holder_dies(tmp_path):
    code = (
        "import sys, time; from rhonn_mj.files import claim_directory; "
        f"claim_directory({str(tmp_path)!r}, what='holder'); print('held', flush=True); "
        "time.sleep(60)"
    )
    holder = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(DirectoryInUse, match=rf"pid {holder.pid} \(holder\)"):
            claim_directory(tmp_path)
        with pytest.raises(DirectoryInUse, match="is inside"):
            claim_directory(tmp_path / "job", check_parents=True)
    finally:
        holder.kill()  # SIGKILL: no cleanup runs, the kernel drops the lock
        holder.wait()
    assert (tmp_path / CLAIM_FILE).exists()  # left behind, stale
    claim_directory(tmp_path)  # taken over
    release_directory(tmp_path)
    assert not (tmp_path / CLAIM_FILE).exists()


@pytest.mark.parametrize("overwrite", [False, True])
def test_second_run_into_a_running_runs_directory_is_refused(tmp_path, overwrite):
    out = tmp_path / "run"
    first = _start(*LONG, f"hydra.run.dir={out}", cwd=tmp_path)
    try:
        _wait_for_claim(out, first)
        second = run_script(
            "run.py",
            *SHORT,
            f"hydra.run.dir={out}",
            f"overwrite={str(overwrite).lower()}",
            cwd=tmp_path,
        )
        assert second.returncode == 2, second.stderr
        lines = [line for line in second.stderr.splitlines() if "HYDRA_FULL_ERROR" not in line]
        assert len(lines) == 1 and "in use by" in lines[0] and str(first.pid) in lines[0]
        time.sleep(3)  # into its loop (stopped while building, a run writes nothing)
    finally:
        _stop(first)
    assert first.returncode in (0, 130)
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == ("ok" if first.returncode == 0 else "interrupted")
    assert metrics["sim_time_s"] > 1.0  # the first run's record (the second's was 1 s long)
    # the record is the first run's: its horizon, its experiment
    overrides = (out / ".hydra" / "overrides.yaml").read_text()
    assert "sim.duration=2000" in overrides and "paper_sim2" not in overrides


def test_run_into_a_running_sweeps_directory_is_refused(tmp_path):
    sweep = tmp_path / "sweep"
    first = _start("-m", *LONG, f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    try:
        _wait_for_claim(sweep, first)
        second = run_script("run.py", *SHORT, f"hydra.run.dir={sweep / '0'}", cwd=tmp_path)
        assert second.returncode == 2 and "is inside" in second.stderr, second.stderr
        again = run_script("run.py", "-m", *SHORT, f"hydra.sweep.dir={sweep}", cwd=tmp_path)
        assert again.returncode == 2 and "in use by" in again.stderr, again.stderr
    finally:
        _stop(first)


@pytest.mark.parametrize(
    "path", ["trajectory.npz", "metrics.json", "run.log", "../other/run.rrd", "/tmp/x.rrd"]
)
def test_recording_path_outside_the_run_or_over_its_files_is_a_bad_setting(tmp_path, path):
    out = tmp_path / "run"
    proc = run_script(
        "run.py",
        *SHORT[:3],
        "recording=file",
        f"recording.path={path}",
        f"hydra.run.dir={out}",
        cwd=tmp_path,
    )
    assert proc.returncode == 2, proc.stderr
    assert "recording.path" in proc.stderr
    assert not (out / "metrics.json").exists()
    assert not os.path.exists("/tmp/x.rrd") or path != "/tmp/x.rrd"


@pytest.mark.parametrize("other", ["fleet.json", "comparison.csv", "tuned.yaml"])
def test_a_run_into_another_tools_results_is_refused_even_with_overwrite(tmp_path, other):
    out = tmp_path / "out"
    out.mkdir()
    (out / other).write_text("another tool's result\n")
    proc = run_script("run.py", *SHORT, f"hydra.run.dir={out}", "overwrite=true", cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert "another tool's results" in proc.stderr and other in proc.stderr
    assert (out / other).read_text() == "another tool's result\n"
    assert not (out / "metrics.json").exists()
