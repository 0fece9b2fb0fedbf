"""A user's own config directory reaches the entry points, Hydra's two standard ways.

``--config-dir DIR`` and ``hydra.searchpath=[file://DIR]`` give ``run`` a preset that is
only in DIR, ``compare`` both its own grid (the outer config) and that preset (the
grid's inner ``compose`` of every run), and ``tune`` a tune preset of DIR that chooses
DIR's experiment (the tuning's checks and its trial compose again); a directory that does
not exist is one line and exit status 2, before anything is written.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from conftest import ROOT, run_script

from rhonn_mj.runners.exit_status import EXIT_CODES

SHORT = ["sim.duration=0.5", "metrics.t_start=0.1", "recording=off"]


@pytest.fixture
def user_dir(tmp_path) -> Path:
    """A config dir with an experiment preset (paper_sim1 under another name) and a
    reduced comparison grid that uses it: neither is in conf/."""
    d = tmp_path / "my_conf"
    (d / "experiment").mkdir(parents=True)
    text = (ROOT / "conf/experiment/paper_sim1.yaml").read_text()
    assert "name: paper_sim1\n" in text
    (d / "experiment" / "my_arm.yaml").write_text(text.replace("name: paper_sim1", "name: my_arm"))
    (d / "tune").mkdir()
    tune = (ROOT / "conf/tune/arm_pid.yaml").read_text()
    assert "override /experiment: paper_sim1_disturbed\n" in tune
    (d / "tune" / "my_tune.yaml").write_text(
        tune.replace("override /experiment: paper_sim1_disturbed", "override /experiment: my_arm")
    )
    (d / "my_grid.yaml").write_text(
        "defaults: [compare_schema, _self_]\n"
        "sensors: [ideal]\n"
        "overrides: [sim.duration=0.5, metrics.t_start=0.1]\n"
        "families:\n"
        "  arm:\n"
        "    plants: [single_link_arm]\n"
        "    cases: [{name: mine, experiment: my_arm}]\n"
        "    controllers: [{kind: rhonn, preset: rhonn}, {kind: pid, preset: pid}]\n"
    )
    return d


@pytest.mark.parametrize("how", ["--config-dir", "hydra.searchpath"])
def test_a_preset_of_the_users_dir_reaches_run(user_dir, tmp_path, how):
    where = (
        ["--config-dir", str(user_dir)]
        if how == "--config-dir"
        else [f"hydra.searchpath=[file://{user_dir}]"]
    )
    out = tmp_path / "r"
    proc = run_script(
        "run.py", *where, "experiment=my_arm", *SHORT, f"hydra.run.dir={out}", cwd=tmp_path
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "ok" and metrics["control_steps"] == 500
    assert "my_arm:" in proc.stdout  # the run's name, from the user's preset


#: The shipped grid cut to the user's experiment, one plant and sensor, two controllers.
GRID = [
    "~families.rig",
    "families.arm.cases=[{name:mine,experiment:my_arm}]",
    "families.arm.controllers=[{kind:rhonn,preset:rhonn},{kind:pid,preset:pid}]",
    "sensors=[ideal]",
    "overrides=['sim.duration=0.5','metrics.t_start=0.1']",
]


def _rows(out: Path) -> list[tuple[str, str, str]]:
    with (out / "comparison.csv").open() as f:
        return [(r["experiment"], r["controller"], r["status"]) for r in csv.DictReader(f)]


@pytest.mark.parametrize("how", ["--config-dir", "hydra.searchpath"])
def test_the_users_presets_reach_the_runs_of_compare(user_dir, tmp_path, how):
    where = (
        ["--config-dir", str(user_dir)]
        if how == "--config-dir"
        else [f"hydra.searchpath=[file://{user_dir}]"]
    )
    out = tmp_path / "c"
    proc = run_script("compare.py", *where, *GRID, f"hydra.run.dir={out}", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert _rows(out) == [("my_arm", "rhonn", "ok"), ("my_arm", "pid", "ok")]


def test_the_users_own_grid_reaches_compare(user_dir, tmp_path):
    # Hydra finds a primary config (--config-name) in --config-dir, not in hydra.searchpath
    out = tmp_path / "c"
    proc = run_script(
        "compare.py",
        "--config-name",
        "my_grid",
        "--config-dir",
        str(user_dir),
        f"hydra.run.dir={out}",
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert _rows(out) == [("my_arm", "rhonn", "ok"), ("my_arm", "pid", "ok")]


@pytest.mark.parametrize("how", ["--config-dir", "hydra.searchpath"])
def test_the_users_tune_preset_and_experiment_reach_tune(user_dir, tmp_path, how):
    where = (
        ["--config-dir", str(user_dir)]
        if how == "--config-dir"
        else [f"hydra.searchpath=[file://{user_dir}]"]
    )
    out = tmp_path / "t"
    proc = run_script(
        "tune.py", *where, "tune=my_tune", *SHORT[:2], f"hydra.run.dir={out}", cwd=tmp_path
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    trial = json.loads((out / "trial.json").read_text())
    assert [run["status"] for run in trial["runs"]] == ["ok"]
    assert any(o == "tune=my_tune" for o in trial["overrides"])


def test_without_the_users_dir_its_preset_is_unknown(user_dir, tmp_path):
    proc = run_script("run.py", "experiment=my_arm", *SHORT, cwd=tmp_path)
    assert proc.returncode == EXIT_CODES["setting"]
    assert "my_arm" in proc.stderr


@pytest.mark.parametrize(
    "args",
    [
        ["--config-dir", "{missing}"],
        ["-cd", "{missing}"],
        ["hydra.searchpath=[file://{missing}]"],
    ],
)
def test_a_config_dir_that_does_not_exist_is_one_line_and_exit_2(tmp_path, args):
    missing = tmp_path / "no_such_dir"
    args = [a.format(missing=missing) for a in args]
    for script in ("run.py", "compare.py"):
        out = tmp_path / script
        proc = run_script(script, *args, *SHORT, f"hydra.run.dir={out}", cwd=tmp_path)
        assert proc.returncode == EXIT_CODES["setting"], proc.stderr[-2000:]
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and str(missing) in lines[0], proc.stderr
        assert not out.exists()
