"""The comparison runner on a small grid: one row per run, the oracle marked, a run that
cannot be built recorded as an error without stopping the others, outputs written."""

from __future__ import annotations

import csv

import pytest
from conftest import compose_config, run_script

from rhonn_mj.runners.compare import (
    COLUMNS,
    CompareCase,
    CompareConfig,
    CompareFamily,
    ComparePreset,
    run_comparison,
)

SHORT = ["sim.duration=0.6", "metrics.t_start=0.1"]


def _grid(controllers) -> CompareConfig:
    return CompareConfig(
        families={
            "rig": CompareFamily(
                unit="deg",
                plants=["heli_yaw"],
                cases=[CompareCase(name="heli_course", experiment="heli_course")],
                controllers=controllers,
            )
        },
        sensors=["ideal"],
        overrides=SHORT,
    )


def test_a_small_grid_writes_one_row_per_run(tmp_path):
    grid = _grid(
        [
            ComparePreset(kind="adrc", preset="heli_adrc"),
            ComparePreset(kind="computed_torque", preset="heli_computed_torque"),
            # the truth channel has no rho = 2 normal form of a lagged actuator
            ComparePreset(
                kind="computed_torque",
                preset="heli_computed_torque",
                overrides=["plant.relative_degree=2", "controller.control_gain=[1,2]"],
            ),
        ]
    )
    rows = run_comparison(grid, compose=lambda o: compose_config(*o), out_dir=tmp_path, quiet=True)
    assert [r["status"] for r in rows] == ["ok", "ok", "error"]
    assert "relative degree is 3" in rows[2]["message"]
    assert [r["oracle"] for r in rows] == [False, True, True]
    assert all(r["rms_tracking_error"] > 0 for r in rows[:2])
    assert rows[2].get("rms_tracking_error") is None  # nothing measured for the error row
    with open(tmp_path / "comparison.csv") as f:
        saved = list(csv.DictReader(f))
    assert list(saved[0]) == list(COLUMNS) and len(saved) == 3
    md = (tmp_path / "comparison.md").read_text()
    assert "[oracle: true state and model]" in md and "| error |" in md
    assert (tmp_path / "comparison.png").stat().st_size > 0


def test_an_unknown_kind_is_named_before_any_run(tmp_path):
    grid = _grid([ComparePreset(kind="lqr", preset="pid")])
    with pytest.raises(ValueError, match="unknown controller 'lqr'; known: rhonn, pid"):
        run_comparison(grid, compose=lambda o: compose_config(*o), out_dir=tmp_path)
    assert not any(tmp_path.iterdir())


def _tuned_file(tmp_path, overrides):
    path = tmp_path / "tuned.yaml"
    path.write_text(
        "n_trials: 7\nsensor: ideal\nfamilies:\n  rig:\n"
        "  - {kind: adrc, preset: heli_adrc, tune: heli_adrc, experiment: heli_course,"
        f" objective: 0.01, overrides: {overrides}}}\n"
    )
    return path


def test_tuned_settings_join_the_grid_with_an_equal_budget_table(tmp_path):
    """A tuned.yaml's entries become rows of their own (labelled by the budget, their
    values in the CSV) and the equal-budget table puts each beside its hand-set preset."""
    grid = _grid([ComparePreset(kind="adrc", preset="heli_adrc")])
    grid.tuned = str(_tuned_file(tmp_path, "[controller.observer_bandwidth=60.0]"))
    out = tmp_path / "out"  # not beside tuned.yaml: another tool's output is refused
    rows = run_comparison(grid, compose=lambda o: compose_config(*o), out_dir=out, quiet=True)
    assert [(r["budget"], r["overrides"]) for r in rows] == [
        ("", ""),
        (7, "controller.observer_bandwidth=60.0"),
    ]
    # the tuned setting is really applied: another observer, another error
    assert rows[0]["rms_tracking_error"] != rows[1]["rms_tracking_error"]
    md = (out / "comparison.md").read_text()
    assert "| adrc (heli_adrc, tuned: 7 trials) |" in md
    line = next(x for x in md.splitlines() if x.startswith("| adrc | heli_course |"))
    deg = 180.0 / 3.141592653589793
    assert f"heli_adrc: {rows[0]['rms_tracking_error'] * deg:.3g} |" in line
    assert f"| {rows[1]['rms_tracking_error'] * deg:.3g} |" in line
    assert "observer_bandwidth = 60" in line


def test_a_bad_tuned_file_is_named_before_any_run(tmp_path):
    grid = _grid([ComparePreset(kind="adrc", preset="heli_adrc")])
    grid.tuned = str(tmp_path / "missing.yaml")
    with pytest.raises(ValueError, match="tuned: no file .*missing.yaml"):
        run_comparison(grid, compose=lambda o: compose_config(*o), out_dir=tmp_path / "out")
    grid.tuned = str(_tuned_file(tmp_path, "[]").with_name("tuned.yaml"))
    grid.families["arm"] = grid.families.pop("rig")
    with pytest.raises(
        ValueError, match="tuned: .*tuned.yaml': family 'rig' is not in compare.families"
    ):
        run_comparison(grid, compose=lambda o: compose_config(*o), out_dir=tmp_path / "out")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ("overrides: controller.bandwidth=50", r"overrides must be a list of key=value"),
        ("overrides: [controller.bandwidth]", r"overrides must be a list of key=value"),
        ("kind: pid, overrides: []", r"preset 'heli_adrc' is of kind 'adrc', not 'pid'"),
        ("preset: nosuch, overrides: []", r"no controller preset 'nosuch'"),
    ],
)
def test_a_tuned_file_with_bad_entries_is_named(tmp_path, entry, message):
    base = {"kind": "adrc", "preset": "heli_adrc", "experiment": "heli_course"}
    fields = dict(base)
    for part in entry.split(", "):
        key, value = part.split(": ", 1)
        fields[key] = value
    text = ", ".join(f"{k}: {v}" for k, v in fields.items())
    path = tmp_path / "tuned.yaml"
    path.write_text(f"n_trials: 7\nsensor: ideal\nfamilies:\n  rig:\n  - {{{text}}}\n")
    grid = _grid([ComparePreset(kind="adrc", preset="heli_adrc")])
    grid.tuned = str(path)
    with pytest.raises(ValueError, match=r"tuned: .*families.rig\[0\].*" + message):
        run_comparison(grid, compose=lambda o: compose_config(*o), out_dir=tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_compare_names_a_missing_tuned_file_with_exit_status_2(tmp_path):
    out = f"hydra.run.dir={tmp_path / 'out'}"
    proc = run_script("compare.py", out, "tuned=/no/such.yaml", cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert "error: tuned: no file '/no/such.yaml'" in proc.stderr
    assert "Traceback" not in proc.stderr
