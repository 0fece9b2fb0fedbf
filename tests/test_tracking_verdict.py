"""An honest status: a run that ends ok but plainly did not track is ``tracking: poor``
(rhonn_mj/sim/metrics.py, docs/status.md), in metrics.json, the printout, summaries,
fleets and compare; a run that tracks is ``good``; the exit status stays 0."""

from __future__ import annotations

import json
import math

import pytest
from conftest import compose_config, run_script

from rhonn_mj.runners.compare import _value
from rhonn_mj.runners.experiment import build, run
from rhonn_mj.runners.fleet import run_fleet
from rhonn_mj.sim.metrics import tracking_verdict

SHORT = ("sim.duration=3", "metrics.t_start=1", "recording=off")
# The arm needs |u| up to ~4.5 to follow the 1 rad sine against gravity (x2' = -9.8 sin x1
# + 2 u); limited to 2 it falls behind and sits on its limits.
WEAK = ("controller.u_min=-2", "controller.u_max=2")


def test_a_run_that_cannot_follow_is_poor_and_says_why(tmp_path, capsys):
    metrics = run(compose_config("experiment=paper_sim1", *SHORT, *WEAK), out_dir=tmp_path)
    printed = capsys.readouterr().out
    saved = json.loads((tmp_path / "metrics.json").read_text())
    assert saved["status"] == "ok" and saved["tracking"] == metrics["tracking"] == "poor"
    assert saved["rms_tracking_error"] >= 0.5 * saved["reference_rms_deviation"]
    assert saved["saturation_fraction"] > 0.5
    reason = saved["tracking_reason"]
    assert "reference's RMS deviation" in reason and "input saturated" in reason
    assert "  tracking" in printed and "POOR: RMS error" in printed


def test_a_run_that_tracks_is_good(tmp_path, capsys):
    metrics = run(compose_config("experiment=paper_sim1", *SHORT), out_dir=tmp_path)
    assert metrics["status"] == "ok" and metrics["tracking"] == "good"
    assert metrics["tracking_reason"] is None
    assert "POOR" not in capsys.readouterr().out


def test_the_thresholds_are_settings(tmp_path):
    lenient = ("metrics.poor_error_fraction=1e9", "metrics.poor_saturation=1.0")
    metrics = run(
        compose_config("experiment=paper_sim1", *SHORT, *WEAK, *lenient), out_dir=tmp_path
    )
    assert metrics["tracking"] == "good"


@pytest.mark.parametrize(
    ("override", "match"),
    [
        ("metrics.poor_saturation=1.5", r"metrics\.poor_saturation must be in \[0, 1\]"),
        ("metrics.poor_error_fraction=0", r"metrics\.poor_error_fraction must be a finite"),
    ],
)
def test_bad_thresholds_are_named(override, match):
    with pytest.raises(ValueError, match=match):
        build(compose_config("experiment=paper_sim1", *SHORT, override))


def test_the_verdict_rules():
    assert tracking_verdict("ok", 0.4, 1.0, 0.1) == ("good", None)
    assert tracking_verdict("ok", 0.5, 1.0, 0.1)[0] == "poor"  # at the fraction
    assert tracking_verdict("ok", 0.01, 1.0, 0.6)[0] == "poor"  # saturated most of the run
    assert tracking_verdict("ok", 9.0, 0.0, 0.1) == ("good", None)  # constant reference
    assert tracking_verdict("diverged", 9.0, 1.0, 1.0) == (None, None)
    assert tracking_verdict("ok", math.nan, 1.0, 1.0) == (None, None)


def test_a_poor_run_exits_0_and_summarize_shows_it(tmp_path):
    proc = run_script(
        "run.py",
        "experiment=paper_sim1",
        *SHORT,
        *WEAK,
        f"hydra.run.dir={tmp_path / 'runs' / 'weak'}",
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert "POOR" in proc.stdout
    table = run_script("summarize.py", str(tmp_path / "runs"), cwd=tmp_path)
    assert table.returncode == 0, table.stderr
    assert "| ok, POOR |" in table.stdout and "[mrad]" in table.stdout
    wrong = run_script("summarize.py", str(tmp_path / "runs"), "--unit", "mm", cwd=tmp_path)
    assert wrong.returncode != 0 and "cannot be shown in 'mm'" in wrong.stderr


def test_a_fleet_counts_its_poor_plants(tmp_path, capsys):
    cfg = compose_config("experiment=paper_sim1", *SHORT, *WEAK, "fleet.nsim=2")
    summary = run_fleet(cfg, out_dir=tmp_path)
    assert summary["ok"] == 2 and summary["poor"] == 2 and summary["unit"] == "rad"
    saved = json.loads((tmp_path / "fleet.json").read_text())
    assert [r["tracking"] for r in saved["runs"]] == ["poor", "poor"]
    assert "tracking POOR" in capsys.readouterr().out


def test_compare_marks_a_poor_cell_and_shows_the_family_s_unit():
    row = {"status": "ok", "rms_tracking_error": 0.5, "tracking": "poor", "unit": "rad"}
    assert _value(row, "mrad") == "500 POOR"
    slide = {"status": "ok", "rms_tracking_error": 0.002, "tracking": "good", "unit": "m"}
    assert _value(slide, "mm") == "2"
    with pytest.raises(ValueError, match=r"'m' cannot be shown in 'deg'"):
        _value(slide, "deg")


def test_a_sweep_lists_its_poor_jobs_and_exits_0(tmp_path):
    proc = run_script(
        "run.py",
        "-m",
        "experiment=paper_sim1",
        *SHORT,
        "controller.u_max=2,30",
        "controller.u_min=-2",
        f"hydra.sweep.dir={tmp_path / 'sweep'}",
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert "1 job(s) ended ok but tracked POORLY:" in proc.stderr
    assert "controller.u_max=2 " in proc.stderr.split("POORLY:")[1] + " "
