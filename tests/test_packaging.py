"""The wheel: every config, model and module inside, the console scripts, and a run of it.

The repository keeps ``conf/`` and ``models/`` at its top; the build maps them into the
wheel as ``rhonn_mj/conf`` and ``rhonn_mj/models`` (pyproject.toml, setup.py). The wheel
is built from a copy of the source (so the build leaves nothing in the checkout) the way
``pip install .`` builds it. The build alone takes about 10 s: the module is slow.
"""

from __future__ import annotations

import configparser
import importlib
import json
import os
import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest
from conftest import ROOT

pytestmark = pytest.mark.slow

SCRIPTS = {
    "rhonn-run",
    "rhonn-compare",
    "rhonn-fleet",
    "rhonn-tune",
    "rhonn-equal-budget",
    "rhonn-bench",
    "rhonn-summarize",
    "rhonn-figures",
}
_SKIP = (".git", ".venv", "build", "dist", "outputs", "multirun", "__pycache__", "*.egg-info")


def _files(top: Path) -> set[str]:
    """Every file under ``top`` (but caches), relative to ROOT, as posix paths."""
    return {
        p.relative_to(ROOT).as_posix()
        for p in top.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc"
    }


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(*_SKIP))
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "-q",
            "-w",
            str(tmp / "dist"),
            str(src),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    (found,) = (tmp / "dist").glob("rhonn_mj-*.whl")
    return found


def test_the_wheel_holds_every_config_model_and_module(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = {f"rhonn_mj/{path}" for path in _files(ROOT / "conf") | _files(ROOT / "models")}
    modules = {path for path in _files(ROOT / "rhonn_mj") if path.endswith(".py")}
    assert len(shipped) > 50 and "rhonn_mj/conf/config.yaml" in shipped
    assert sorted(shipped - names) == []
    assert sorted(modules - names) == []
    assert not [n for n in names if n.startswith(("experiments/", "tests/", "conf/", "models/"))]


def test_the_wheel_declares_the_console_scripts(wheel):
    with zipfile.ZipFile(wheel) as z:
        (entry_points,) = [n for n in z.namelist() if n.endswith(".dist-info/entry_points.txt")]
        parser = configparser.ConfigParser()
        parser.read_string(z.read(entry_points).decode())
    scripts = dict(parser["console_scripts"])
    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert set(scripts) == SCRIPTS and scripts == declared
    for target in scripts.values():
        module, _, name = target.partition(":")
        assert callable(getattr(importlib.import_module(module), name)), target


def test_the_installed_wheel_runs_from_an_empty_directory(wheel, tmp_path):
    """Installed (not editable) beside this environment's dependencies: the console
    script finds the shipped configs and models from anywhere (the numba cache of a fresh
    install is cold: the kernels compile once)."""
    site = tmp_path / "site"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--no-deps",
            "-q",
            "--target",
            str(site),
            str(wheel),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    empty = tmp_path / "empty"
    empty.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}
    where = subprocess.run(
        [
            sys.executable,
            "-c",
            "import rhonn_mj.resources as r; print(r.conf_dir(), r.models_dir())",
        ],
        cwd=empty,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    assert where == [str(site / "rhonn_mj" / "conf"), str(site / "rhonn_mj" / "models")]
    proc = subprocess.run(
        [
            str(site / "bin" / "rhonn-run"),
            "-m",
            "experiment=paper_sim1",
            "sim.duration=0.5,1",
            "metrics.t_start=0.1",
            "recording=off",
            "hydra.sweep.dir=sweep",
        ],
        cwd=empty,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    steps = sorted(
        json.loads((empty / "sweep" / job / "metrics.json").read_text())["control_steps"]
        for job in ("0", "1")
    )
    assert steps == [500, 1000]
    assert sorted(p.name for p in empty.iterdir()) == ["sweep"]
