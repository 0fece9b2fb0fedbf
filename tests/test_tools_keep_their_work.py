"""The tools keep what finished, refuse what is not theirs, and fail loudly (issue 18):
compare, fleet (and --gather), tune, equal budget, figures, summarize."""

from __future__ import annotations

import csv
import json
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import ROOT, compose_config, run_script

from rhonn_mj.runners import compare as compare_module
from rhonn_mj.runners.compare import (
    ROWS_FILE,
    CompareCase,
    CompareConfig,
    CompareFamily,
    ComparePreset,
    run_comparison,
)

SHORT = ["sim.duration=0.6", "metrics.t_start=0.1"]


def _grid(controllers=None, sensors=("ideal", "encoder"), **kwargs) -> CompareConfig:
    controllers = controllers or [
        ComparePreset(kind="pid", preset="heli_pid"),
        ComparePreset(kind="adrc", preset="heli_adrc"),
    ]
    return CompareConfig(
        families={
            "rig": CompareFamily(
                unit="deg",
                plants=kwargs.pop("plants", ["heli_yaw"]),
                cases=[CompareCase(name="heli_course", experiment="heli_course")],
                controllers=controllers,
            )
        },
        sensors=list(sensors),
        overrides=SHORT,
        **kwargs,
    )


def _compose(o):
    return compose_config(*o)


@pytest.fixture
def built(monkeypatch):
    """The runs built (none, for a bad input: checked by the test's end)."""
    calls = []
    monkeypatch.setattr(compare_module, "build", lambda *a, **k: calls.append(a))
    yield calls
    assert not calls, "a run was built before the bad input was found"


def _csv(path: Path) -> list[dict]:
    with open(path) as f:
        return list(csv.DictReader(f))


# --------------------------------------------------------------------------- compare


def test_a_stopped_comparison_keeps_its_rows_and_resumes_only_the_missing_cells(tmp_path):
    def stopped_at_the_third(o):
        if "sensor=encoder" in o and "controller=heli_pid" in o and "recording=off" in o:
            raise KeyboardInterrupt  # Ctrl-C during the third cell
        return compose_config(*o)

    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        run_comparison(_grid(), compose=stopped_at_the_third, out_dir=out, quiet=True)
    kept = _csv(out / "comparison.csv")
    assert [(r["preset"], r["sensor"], r["status"]) for r in kept] == [
        ("heli_pid", "ideal", "ok"),
        ("heli_adrc", "ideal", "ok"),
    ]
    assert "| pid (heli_pid) | " in (out / "comparison.md").read_text()  # what ran
    assert (out / "comparison.png").stat().st_size > 0
    # a second comparison into it is refused; resume=true runs the two missing cells only
    with pytest.raises(ValueError, match="already holds results .*comparison.csv.*resume=true"):
        run_comparison(_grid(), compose=_compose, out_dir=out, quiet=True)
    composed = []

    def counting(o):
        composed.append(o)
        return compose_config(*o)

    rows = run_comparison(_grid(resume=True), compose=counting, out_dir=out, quiet=True)
    cells = [o for o in composed if "sensor=encoder" in o]
    assert len(cells) == 2 and len(composed) <= 3  # + the check of the grid's overrides
    assert [(r["preset"], r["sensor"]) for r in rows] == [
        ("heli_pid", "ideal"),
        ("heli_adrc", "ideal"),
        ("heli_pid", "encoder"),
        ("heli_adrc", "encoder"),
    ]
    assert [r["rms_tracking_error"] for r in _csv(out / "comparison.csv")][:2] == [
        r["rms_tracking_error"] for r in kept
    ]
    # resuming with another grid is refused: its rows would be mixed with these
    with pytest.raises(ValueError, match="holds the rows of another comparison grid"):
        run_comparison(_grid(sensors=["ideal"], resume=True), compose=_compose, out_dir=out)


@pytest.mark.parametrize("found", ["metrics.json", "fleet.json", "tuned.yaml", ROWS_FILE])
def test_a_comparison_refuses_a_directory_with_any_tools_results(tmp_path, built, found):
    (tmp_path / found).write_text("{}\n")
    with pytest.raises(ValueError, match=f"already holds results \\({found}\\)"):
        run_comparison(_grid(), compose=_compose, out_dir=tmp_path, quiet=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == [found]


def test_a_mistyped_key_in_a_tuned_file_is_named_with_the_file_before_any_run(tmp_path, built):
    tuned = tmp_path / "tuned.yaml"
    tuned.write_text(
        "n_trials: 7\nsensor: ideal\nfamilies:\n  rig:\n"
        "  - {kind: adrc, preset: heli_adrc, tune: heli_adrc, experiment: heli_course,"
        " objective: 0.01, overrides: [controller.observer_bandwith=60.0]}\n"
    )
    grid = _grid(tuned=str(tuned))
    with pytest.raises(ValueError, match=r"tuned: .*tuned.yaml.*controller.observer_bandwith"):
        run_comparison(grid, compose=_compose, out_dir=tmp_path / "out", quiet=True)
    assert not (tmp_path / "out").exists()
    tuned.write_text(tuned.read_text().replace("objective:", "objectve:"))
    with pytest.raises(ValueError, match=r"tuned: .*families.rig\[0\].*'objectve'"):
        run_comparison(_grid(tuned=str(tuned)), compose=_compose, out_dir=tmp_path / "out")


@pytest.mark.parametrize(
    ("grid", "message"),
    [
        (dict(plants=["heli_yaw", "heli_yw"]), r"compare.families.rig.plants: no plant preset"),
        (dict(sensors=["ideal", "encodr"]), r"compare.sensors: no sensor preset 'encodr'"),
    ],
)
def test_an_unknown_plant_or_sensor_is_named_before_any_run(tmp_path, built, grid, message):
    with pytest.raises(ValueError, match=message):
        run_comparison(_grid(**grid), compose=_compose, out_dir=tmp_path / "out", quiet=True)
    assert not (tmp_path / "out").exists()


def test_the_examples_of_the_compare_config_header_parse():
    """Each ``python experiments/compare.py ...`` line of conf/compare.yaml's header is
    composed as Hydra would (its ``overrides=[...]`` used to fail to parse)."""
    header = [
        line.lstrip("# ").split("  #")[0]
        for line in (ROOT / "conf" / "compare.yaml").read_text().splitlines()
        if line.startswith("#   python experiments/compare.py")
    ]
    assert len(header) >= 2
    for line in header:
        args = [a for a in shlex.split(line)[2:] if not a.startswith("hydra.")]
        cfg = compose_config(*args, config_name="compare")
        if any(a.startswith("overrides=") for a in args):
            assert list(cfg.overrides) == ["sim.duration=2", "metrics.t_start=1"]


COMPARE_SMALL = (
    "~families.arm",
    "families.rig.plants=[heli_yaw]",
    "sensors=[ideal]",
)


def test_a_comparison_whose_every_cell_failed_does_not_exit_0(tmp_path):
    proc = run_script(
        "compare.py",
        f"hydra.run.dir={tmp_path / 'out'}",
        *COMPARE_SMALL,
        "families.rig.controllers=[{kind:computed_torque,preset:heli_computed_torque,"
        'overrides:["plant.relative_degree=2","controller.control_gain=[1,2]"]}]',
        'overrides=["sim.duration=0.5","metrics.t_start=0.1"]',
        cwd=tmp_path,
    )
    assert proc.returncode == 3, proc.stderr
    assert "1 of 1 cells did not end ok" in proc.stderr
    assert "error: heli_course heli_course heli_yaw ideal heli_computed_torque" not in proc.stderr
    assert "error: rig heli_course heli_yaw ideal heli_computed_torque" in proc.stderr
    assert "no cell of the comparison ended ok" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert _csv(tmp_path / "out" / "comparison.csv")[0]["status"] == "error"


def _wait_for(predicate, proc, timeout=120.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        if proc.poll() is not None:
            raise AssertionError(f"ended early: {proc.communicate()}")
        time.sleep(0.2)
    proc.kill()
    raise AssertionError("timed out")


def _rows(path: Path) -> int:
    return max(0, len(path.read_text().splitlines()) - 1) if path.is_file() else 0


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_ctrl_c_or_sigterm_keeps_a_comparisons_finished_rows(tmp_path, sig):
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [
            sys.executable,
            str(ROOT / "experiments" / "compare.py"),
            f"hydra.run.dir={out}",
            *COMPARE_SMALL,
            "families.rig.controllers=["
            '{kind:pid,preset:heli_pid,overrides:["sim.duration=0.5"]},'
            '{kind:adrc,preset:heli_adrc,overrides:["sim.duration=0.5"]},'
            '{kind:pid,preset:heli_pid,overrides:["sim.duration=3000"]}]',
            'overrides=["metrics.t_start=0.1"]',
        ],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    _wait_for(lambda: _rows(out / ROWS_FILE) == 2, proc)
    time.sleep(1.0)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted: 2 of 3 cells finished" in err and "resume=true" in err
    assert "Traceback" not in err
    rows = _csv(out / "comparison.csv")
    assert [r["preset"] for r in rows] == ["heli_pid", "heli_adrc"]
    assert all(r["status"] == "ok" for r in rows)
    assert (out / "comparison.md").is_file() and not list(out.glob(".*partial*"))


# --------------------------------------------------------------------------- fleet

FLEET = (
    "experiment=heli_course",
    "controller=heli_pid",
    "metrics.t_start=0.2",
    "recording=off",
    "fleet.nsim=4",
    "fleet.vary=[tail_lag]",
)


def test_a_stopped_fleet_keeps_its_recorded_steps(tmp_path, monkeypatch):
    import numpy as np

    from rhonn_mj.runners import fleet as fleet_module
    from rhonn_mj.runners.fleet import run_fleet

    class Bar:  # the progress bar: Ctrl-C once the first stretch of steps is done
        def __init__(self, total, desc, unit):
            self.desc = desc

        def update(self, k):
            if self.desc.startswith("fleet of") and k > 0:
                raise KeyboardInterrupt

        def close(self):
            pass

    monkeypatch.setattr(fleet_module, "_bar", Bar)
    cfg = compose_config(*FLEET, "sim.duration=3")
    with pytest.raises(KeyboardInterrupt):
        run_fleet(cfg, out_dir=tmp_path)
    doc = json.loads((tmp_path / "fleet.json").read_text())
    assert doc["status"] == doc["summary"]["status"] == "interrupted"
    assert doc["summary"]["interrupted"] == 4 and doc["summary"]["diverged"] == 0
    assert {r["status"] for r in doc["runs"]} == {"interrupted"}
    with np.load(tmp_path / "fleet.npz") as data:
        steps = data["stop"]
        assert list(data["status"]) == ["interrupted"] * 4
    assert 0 < steps.min() == steps.max() < 3000  # the stretch done, not the horizon
    assert all(r["metrics"]["control_steps"] == steps[0] for r in doc["runs"])
    assert not list(tmp_path.glob(".*partial*"))


def test_a_fleet_refuses_a_directory_with_results(tmp_path):
    from rhonn_mj.runners.exit_status import SettingError
    from rhonn_mj.runners.fleet import run_fleet

    (tmp_path / "comparison.csv").write_text("x\n")
    with pytest.raises(SettingError, match=r"already holds results \(comparison.csv\)"):
        run_fleet(compose_config(*FLEET, "sim.duration=0.5"), out_dir=tmp_path, quiet=True)
    (tmp_path / "comparison.csv").unlink()
    (tmp_path / "fleet.json").write_text("{}\n")
    with pytest.raises(SettingError, match="or pass overwrite=true"):
        run_fleet(compose_config(*FLEET, "sim.duration=0.5"), out_dir=tmp_path, quiet=True)
    cfg = compose_config(*FLEET, "sim.duration=0.5", "overwrite=true")
    assert run_fleet(cfg, out_dir=tmp_path, quiet=True)["ok"] == 4


@pytest.fixture(scope="module")
def shards(tmp_path_factory):
    from rhonn_mj.runners.fleet import run_fleet

    base = tmp_path_factory.mktemp("shards")
    for i in range(2):
        cfg = compose_config(*FLEET, "sim.duration=0.5", f"fleet.shard={i}", "fleet.num_shards=2")
        run_fleet(cfg, out_dir=base / f"s{i}", quiet=True)
    return base


def _gather(dirs, out, capsys):
    from rhonn_mj.cli.fleet import gather_main

    code = gather_main([*map(str, dirs), "--out", str(out)])
    return code, capsys.readouterr().err


def _truncate(path: Path) -> None:
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


GATHER_FAULTS = {
    "fleet.json truncated": ("fleet.json", _truncate),
    "fleet.json not JSON": ("fleet.json", lambda p: p.write_text("<html>\n")),
    "fleet.json a list": ("fleet.json", lambda p: p.write_text("[]\n")),
    "fleet.json without meta": (
        "fleet.json",
        lambda p: p.write_text(
            json.dumps({k: v for k, v in json.loads(p.read_text()).items() if k != "meta"})
        ),
    ),
    "fleet.json missing": ("fleet.json", lambda p: p.unlink()),
    "fleet.npz truncated": ("fleet.npz", _truncate),
    "fleet.npz not an npz": ("fleet.npz", lambda p: p.write_text("nope\n")),
    "fleet.npz missing": ("fleet.npz", lambda p: p.unlink()),
    "fleet.json interrupted": (
        "fleet.json",
        lambda p: p.write_text(json.dumps({**json.loads(p.read_text()), "status": "interrupted"})),
    ),
}


@pytest.mark.parametrize("fault", sorted(GATHER_FAULTS))
def test_gather_names_a_missing_or_corrupt_shard_file_and_exits_2(tmp_path, shards, capsys, fault):
    import shutil

    name, spoil = GATHER_FAULTS[fault]
    for i in range(2):
        shutil.copytree(shards / f"s{i}", tmp_path / f"s{i}")
    spoil(tmp_path / "s1" / name)
    code, err = _gather([tmp_path / "s0", tmp_path / "s1"], tmp_path / "all", capsys)
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: gather: "), err
    assert str(tmp_path / "s1") in lines[0]
    assert not (tmp_path / "all").exists()


def test_gather_refuses_an_occupied_output(tmp_path, shards, capsys):
    (tmp_path / "metrics.json").write_text("{}\n")
    code, err = _gather([shards / "s0", shards / "s1"], tmp_path, capsys)
    assert code == 2 and "already holds results (metrics.json)" in err
    code, err = _gather([shards / "s0", shards / "s1"], tmp_path / "all", capsys)
    assert code == 0, err


def test_a_fleet_whose_every_plant_diverged_does_not_exit_0(tmp_path):
    proc = run_script(
        "fleet.py",
        *FLEET,
        "sim.duration=0.5",
        "metrics.divergence_bound=1e-9",
        f"hydra.run.dir={tmp_path / 'out'}",
        cwd=tmp_path,
    )
    assert proc.returncode == 1, proc.stderr
    assert "every plant of the fleet (4) diverged" in proc.stderr
    assert json.loads((tmp_path / "out" / "fleet.json").read_text())["status"] == "diverged"


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_ctrl_c_or_sigterm_keeps_a_fleets_recorded_steps(tmp_path, sig):
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [
            sys.executable,
            str(ROOT / "experiments" / "fleet.py"),
            *FLEET,
            "fleet.nsim=2",
            "sim.duration=2000",
            f"hydra.run.dir={out}",
        ],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    _wait_for(lambda: (out / ".hydra").is_dir(), proc)
    time.sleep(12.0)  # past building and compiling, into the loop
    proc.send_signal(sig)
    start = time.monotonic()
    _, err = proc.communicate(timeout=60)
    assert time.monotonic() - start < 10
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted: 2 of 2 plants stopped" in err
    doc = json.loads((out / "fleet.json").read_text())
    assert doc["status"] == "interrupted"
    steps = doc["runs"][0]["metrics"]["control_steps"]
    assert 0 < steps < 2_000_000


# --------------------------------------------------------------------------- tune, equal budget

TUNE = ("tune=arm_pid", "sim.duration=2", "metrics.t_start=1", "metrics.divergence_bound=1e-9")


@pytest.mark.parametrize("form", ["sweep", "one trial"])
def test_a_tuning_in_which_every_run_diverged_does_not_exit_0(tmp_path, form):
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    args = (
        ("-m", *TUNE, "hydra.sweeper.n_trials=2", f"hydra.sweep.dir={tmp_path / 'sweep'}")
        if form == "sweep"
        else (*TUNE, f"hydra.run.dir={tmp_path / 'run'}")
    )
    proc = run_script("tune.py", *args, cwd=tmp_path)
    assert proc.returncode == 1, proc.stderr
    assert "every objective is tune.penalty" in proc.stderr and " diverged of " in proc.stderr
    assert "Traceback" not in proc.stderr


def test_equal_budget_never_writes_a_penalty_as_a_tuned_setting(tmp_path, monkeypatch):
    from rhonn_mj.runners import equal_budget
    from rhonn_mj.runners.compare import CompareBudget, CompareFamily

    def tuning(cmd, **kwargs):  # what `rhonn-tune -m` leaves: one of two plants diverged
        sweep = Path(next(a for a in cmd if a.startswith("hydra.sweep.dir=")).partition("=")[2])
        (sweep / "0").mkdir(parents=True)
        runs = [{"status": "ok", "score": 0.01}, {"status": "diverged", "score": 1000.0}]
        (sweep / "0" / "trial.json").write_text(json.dumps({"objective": 500.005, "runs": runs}))
        (sweep / "optimization_results.yaml").write_text(
            "best_params: {controller.bandwidth: 20.0}\nbest_value: 500.005\n"
        )
        return subprocess.CompletedProcess(cmd, 0, "", "")

    monkeypatch.setattr(equal_budget.subprocess, "run", tuning)
    budget = CompareBudget(n_trials=1, sensor="encoder", tune={"arm": ["arm_pid"]})
    with pytest.raises(RuntimeError, match=r"tuning arm_pid found nothing for controller pid"):
        equal_budget.run_budget(budget, {"arm": CompareFamily()}, out_dir=tmp_path, quiet=True)
    assert not (tmp_path / "tuned.yaml").exists()


# --------------------------------------------------------------------------- figures, summarize


@pytest.fixture(scope="module")
def a_run(tmp_path_factory):
    from rhonn_mj.runners.experiment import run

    out = tmp_path_factory.mktemp("runs") / "r0"
    cfg = compose_config(
        "experiment=paper_sim1", "sim.duration=0.5", "metrics.t_start=0.1", "recording=off"
    )
    run(cfg, out_dir=out, quiet=True)
    return out


def _figures(capsys, *argv):
    from rhonn_mj.cli.figures import main

    try:
        main([str(a) for a in argv])
        code = 0
    except SystemExit as exc:
        code = exc.code
    return code, capsys.readouterr().err


def test_figures_refuse_an_occupied_output_and_write_atomically(tmp_path, a_run, capsys):
    import matplotlib.figure

    out = tmp_path / "figs"
    assert _figures(capsys, a_run, "--out", out)[0] == 0
    before = (out / "tracking.png").read_bytes()
    code, err = _figures(capsys, a_run, "--out", out)
    assert code == 2 and err.count("\n") == 1 and "already holds figures (" in err
    assert (out / "tracking.png").read_bytes() == before
    save = matplotlib.figure.Figure.savefig

    def interrupted(self, fname, **kwargs):  # Ctrl-C half-way through writing the PNG
        save(self, fname, **kwargs)
        Path(fname).write_bytes(Path(fname).read_bytes()[:100])
        raise KeyboardInterrupt

    matplotlib.figure.Figure.savefig = interrupted
    try:
        with pytest.raises(KeyboardInterrupt):
            _figures(capsys, a_run, "--out", out, "--overwrite")
    finally:
        matplotlib.figure.Figure.savefig = save
    assert (out / "tracking.png").read_bytes() == before  # the old figure, whole
    assert not list(out.glob(".*partial*"))


@pytest.mark.parametrize(
    ("spoil", "named"),
    [
        (lambda d: (d / "trajectory.npz").unlink(), "trajectory.npz: no trajectory"),
        (lambda d: (d / "trajectory.npz").write_text("x"), "trajectory.npz: not a readable"),
        (lambda d: (d / "metrics.json").write_text("{"), "metrics.json: not a readable"),
    ],
)
def test_figures_name_a_missing_or_unreadable_input(tmp_path, a_run, capsys, spoil, named):
    import shutil

    run_dir = tmp_path / "run"
    shutil.copytree(a_run, run_dir)
    spoil(run_dir)
    code, err = _figures(capsys, run_dir, "--out", tmp_path / "figs")
    assert code == 2 and err.count("\n") == 1 and named in err and str(run_dir) in err, err
    assert not (tmp_path / "figs").exists()


def _summarize(capsys, *argv):
    from rhonn_mj.cli.summarize import main

    try:
        main([str(a) for a in argv])
        code = 0
    except SystemExit as exc:
        code = exc.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_summarize_names_bad_inputs_and_refuses_an_occupied_output(tmp_path, a_run, capsys):
    import shutil

    code, _, err = _summarize(capsys, tmp_path / "nosuch")
    assert code == 2 and err == f"error: {tmp_path / 'nosuch'}: no such directory\n"
    runs = tmp_path / "runs"
    shutil.copytree(a_run, runs / "good")
    shutil.copytree(a_run, runs / "bad")
    (runs / "bad" / ".hydra").mkdir(exist_ok=True)
    (runs / "bad" / ".hydra" / "overrides.yaml").write_text("- [unclosed\n")
    (runs / "bad" / "metrics.json").write_text("[1, 2]\n")
    code, out, err = _summarize(capsys, runs)
    assert code == 2 and "| unreadable |" in out and "| ok |" in out
    assert f"{runs / 'bad' / '.hydra' / 'overrides.yaml'}: unreadable" in err
    assert f"{runs / 'bad' / 'metrics.json'}: unreadable" in err
    assert "Traceback" not in err
    table = tmp_path / "table.md"
    table.write_text("mine\n")
    code, _, err = _summarize(capsys, runs / "good", "--out", table)
    assert code == 2 and "exists" in err and table.read_text() == "mine\n"
    code, _, err = _summarize(capsys, runs / "good", "--out", table, "--overwrite")
    assert code == 0 and "| ok |" in table.read_text()


def test_a_refused_comparison_leaves_the_config_of_the_results_there(tmp_path):
    out = tmp_path / "out"
    (out / ".hydra").mkdir(parents=True)
    (out / ".hydra" / "config.yaml").write_text("the earlier comparison's\n")
    (out / "comparison.csv").write_text("controller\n")
    proc = run_script("compare.py", f"hydra.run.dir={out}", *COMPARE_SMALL, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert "already holds results (comparison.csv)" in proc.stderr
    assert (out / ".hydra" / "config.yaml").read_text() == "the earlier comparison's\n"


def test_equal_budget_refuses_a_directory_with_results(tmp_path, monkeypatch):
    from rhonn_mj.runners import equal_budget
    from rhonn_mj.runners.compare import CompareBudget, CompareFamily

    monkeypatch.setattr(equal_budget.subprocess, "run", lambda *a, **k: pytest.fail("tuned"))
    (tmp_path / "tuned.yaml").write_text("n_trials: 1\n")
    budget = CompareBudget(n_trials=1, sensor="encoder", tune={"arm": ["arm_pid"]})
    with pytest.raises(ValueError, match=r"already holds results \(tuned.yaml\)"):
        equal_budget.run_budget(budget, {"arm": CompareFamily()}, out_dir=tmp_path, quiet=True)
    assert (tmp_path / "tuned.yaml").read_text() == "n_trials: 1\n"
