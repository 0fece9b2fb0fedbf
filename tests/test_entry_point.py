"""experiments/run.py as a user runs it: Hydra's run dir, sweeps, exit status."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(ROOT / "experiments/run.py"), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_run_writes_into_hydra_run_dir_and_prints_a_summary(tmp_path):
    out = tmp_path / "the_run"
    proc = _run("sim.duration=0.5", "metrics.t_start=0.1", f"hydra.run.dir={out}", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "rms tracking error" in proc.stdout
    assert json.loads((out / "metrics.json").read_text())["control_steps"] == 500
    assert (out / "trajectory.npz").exists() and (out / "run.rrd").exists()


def test_sweep_runs_each_job_in_its_own_dir(tmp_path):
    proc = _run(
        "-m",
        "experiment=paper_sim1,paper_sim1_disturbed",
        "sim.duration=0.3",
        "metrics.t_start=0.1",
        "recording=off",
        f"hydra.sweep.dir={tmp_path / 'sweep'}",
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    names = sorted(
        json.loads(p.read_text())["status"] + p.parent.name
        for p in (tmp_path / "sweep").glob("*/metrics.json")
    )
    assert names == ["ok0", "ok1"]


def test_diverged_run_exits_non_zero(tmp_path):
    proc = _run(
        "experiment=paper_sim1",
        "sim.duration=3",
        "metrics.t_start=1",
        "recording=off",
        "controller.gamma1=1e9",  # W1 grows without bound
        f"hydra.run.dir={tmp_path / 'd'}",
        cwd=tmp_path,
    )
    assert proc.returncode != 0
    assert json.loads((tmp_path / "d/metrics.json").read_text())["status"] == "diverged"


def test_bad_setting_fails_before_simulating_with_the_name(tmp_path):
    proc = _run("plant.sensor=nope", f"hydra.run.dir={tmp_path / 'b'}", cwd=tmp_path)
    assert proc.returncode != 0
    assert "plant.sensor" in proc.stderr and "shoulder_angle" in proc.stderr
    assert not (tmp_path / "b/metrics.json").exists()


_COUNTING = """
import atexit, contextlib, sys
from hydra._internal.config_loader_impl import ConfigLoaderImpl
import rhonn_mj.cli.common as common
if sys.argv.pop(1) == "hydra":  # Hydra's own two compositions
    common.single_compose = contextlib.nullcontext
impl = ConfigLoaderImpl._load_configuration_impl
count = [0]
def counted(*args, **kwargs):
    count[0] += 1
    return impl(*args, **kwargs)
ConfigLoaderImpl._load_configuration_impl = counted
atexit.register(lambda: print("compositions:", count[0]))
from rhonn_mj.cli.run import main
main()
"""


def test_a_single_run_composes_once_and_writes_what_hydras_two_compositions_write(tmp_path):
    args = ["sim.duration=0.2", "metrics.t_start=0.1", "recording=off", "+hydra.job.env_set.A=1"]
    files = {}
    for way in ("hydra", "ours"):
        out = tmp_path / way
        proc = subprocess.run(
            [sys.executable, "-c", _COUNTING, way, *args, f"hydra.run.dir={out}"],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert proc.returncode == 0, proc.stderr
        n = 2 if way == "hydra" else 1
        assert proc.stdout.strip().endswith(f"compositions: {n}"), proc.stdout
        files[way] = {
            name: (out / ".hydra" / name).read_text().replace(str(out), "OUT")
            for name in ("config.yaml", "hydra.yaml", "overrides.yaml")
        }
    assert "hydra.mode=RUN" in files["ours"]["hydra.yaml"]
    assert files["ours"] == files["hydra"]


def test_the_entry_points_skip_mujocos_opengl_unless_the_user_sets_it(tmp_path):
    code = "import os, sys, rhonn_mj.cli.run; print(os.environ['MUJOCO_GL'], 'glfw' in sys.modules)"
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    for value, expected in ((None, "disable False"), ("osmesa", "osmesa")):
        if value is not None:
            env["MUJOCO_GL"] = value
        proc = subprocess.run(
            [sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True
        )
        assert proc.returncode == 0, proc.stderr
        assert proc.stdout.startswith(expected), proc.stdout
