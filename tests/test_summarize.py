"""``rhonn-summarize``: a column per swept setting, the presets' names, units, a CSV beside.

The run dirs are written by hand (``metrics.json`` and Hydra's ``.hydra`` files, as a
sweep leaves them), so these tests run no simulation.
"""

from __future__ import annotations

import csv
import json
import math

import pytest
import yaml

from rhonn_mj.cli import summarize


def make_run(root, name, overrides, metrics, choices=None):
    run = root / name
    (run / ".hydra").mkdir(parents=True)
    (run / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump(overrides))
    if choices is not None:
        hydra = {"hydra": {"runtime": {"choices": choices}}}
        (run / ".hydra" / "hydra.yaml").write_text(yaml.safe_dump(hydra))
    (run / "metrics.json").write_text(json.dumps(metrics))
    return run


def ok(rms, **extra):
    return {"status": "ok", "controller": "rhonn", "unit": "rad", "rms_tracking_error": rms,
            "max_tracking_error": 2 * rms, "saturation_fraction": 0.01, **extra}  # fmt: skip


@pytest.fixture
def sweep(tmp_path):
    root = tmp_path / "sweep"
    common = ["experiment=heli_course", "recording=off"]
    choices = {"experiment": "heli_course", "controller": "heli_rho3", "recording": "off"}
    make_run(root, "0", [*common, "plant=heli_yaw_light", "seed=0"], ok(0.002), choices)
    make_run(root, "1", [*common, "plant=heli_yaw", "seed=0"], ok(0.004), choices)
    make_run(root, "2", [*common, "plant=heli_yaw", "seed=1"], {"status": "diverged"}, choices)
    return root


def test_each_swept_setting_is_its_own_column_and_the_presets_are_named(sweep, capsys):
    summarize.main([str(sweep), "--unit", "deg"])
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "Every run: `experiment=heli_course`"  # shared, not a column
    header = [c.strip() for c in out[2].strip("|").split("|")]
    assert header[:5] == ["run", "plant", "seed", "experiment", "controller preset"]
    assert "RMS error [deg]" in header and "recording" not in header
    first = [c.strip() for c in out[4].strip("|").split("|")]
    assert first[:5] == ["0", "heli_yaw_light", "0", "heli_course", "heli_rho3"]
    assert first[header.index("RMS error [deg]")] == f"{math.degrees(0.002):.3g}"
    diverged = [c.strip() for c in out[6].strip("|").split("|")]
    assert diverged[header.index("status")] == "diverged"
    assert diverged[header.index("RMS error [deg]")] == "-"


def test_the_preset_falls_back_to_the_overrides(tmp_path, capsys):
    make_run(tmp_path / "s", "a", ["controller=heli_pid", "plant=heli_yaw"], ok(0.1))
    make_run(tmp_path / "s", "b", ["controller=heli_adrc", "plant=heli_yaw"], ok(0.2))
    summarize.main([str(tmp_path / "s")])
    lines = capsys.readouterr().out.splitlines()
    header = [c.strip() for c in lines[2].strip("|").split("|")]
    assert "controller" not in header[1:3]  # the swept preset is the preset column, once
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in lines[4:6]]
    assert [r[header.index("controller preset")] for r in rows] == ["heli_pid", "heli_adrc"]
    assert [r[header.index("experiment")] for r in rows] == ["-", "-"]


def test_the_csv_holds_the_same_columns_at_full_precision(sweep, tmp_path):
    path = tmp_path / "summary.csv"
    summarize.main([str(sweep), "--unit", "mrad", "--csv", str(path)])
    with open(path, newline="") as f:
        table = list(csv.DictReader(f))
    assert [r["plant"] for r in table] == ["heli_yaw_light", "heli_yaw", "heli_yaw"]
    assert [r["seed"] for r in table] == ["0", "0", "1"]
    assert float(table[1]["RMS error [mrad]"]) == pytest.approx(4.0, rel=1e-12)
    assert float(table[1]["max error [mrad]"]) == pytest.approx(8.0, rel=1e-12)
    assert table[2]["RMS error [mrad]"] == "" and table[2]["status"] == "diverged"
    assert float(table[0]["saturated"]) == 0.01


def test_an_existing_csv_is_refused_unless_forced(sweep, tmp_path, capsys):
    path = tmp_path / "summary.csv"
    path.write_text("keep me\n")
    with pytest.raises(SystemExit) as exc:
        summarize.main([str(sweep), "--csv", str(path)])
    assert exc.value.code == 2
    assert "--csv" in capsys.readouterr().err and path.read_text() == "keep me\n"
    summarize.main([str(sweep), "--csv", str(path), "--force"])
    assert path.read_text().startswith("run,plant,seed,")


def test_a_failed_csv_write_leaves_nothing(tmp_path):
    class Broken:
        def __iter__(self):
            raise OSError("disk full")

    path = tmp_path / "summary.csv"
    with pytest.raises(OSError):
        summarize.write_csv(path, ["run"], [Broken()])
    assert list(tmp_path.iterdir()) == []


def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        summarize.main([str(tmp_path / "missing")])
    assert exc.value.code == 2 and "no such directory" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        summarize.main([str(tmp_path), "--csv", str(tmp_path / "no" / "x.csv")])
    assert exc.value.code == 2


def test_a_job_that_wrote_no_metrics_is_a_row_with_its_status(sweep, capsys):
    """A sweep's bad-setting job has only .hydra/ (its job_status.json says why): it is
    in the table, not silently left out (found by a new-user trial)."""
    job = sweep / "3"
    (job / ".hydra").mkdir(parents=True)
    (job / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump(["seed=-1"]))
    (job / ".hydra" / "job_status.json").write_text(json.dumps({"status": "setting"}))
    summarize.main([str(sweep)])
    out = capsys.readouterr().out.splitlines()
    start = next(i for i, line in enumerate(out) if line.startswith("| run"))
    header = [c.strip() for c in out[start].strip("|").split("|")]
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in out[start + 2 :]]
    assert [r[0] for r in rows] == ["0", "1", "2", "3"]
    assert rows[3][header.index("status")] == "setting"
