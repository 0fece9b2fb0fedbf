"""Results as data: the render check, the renderer's bad input, and the smoke check.

- the generated blocks of README.md and docs/ are what ``studies/render.py`` renders from
  the committed ``results/*.json`` (a hand edit or a stale table fails here);
- a results file that is missing, truncated or of another study is a one-line error
  naming it, and nothing is written; results made from other code are named in one line;
- the smoke check re-runs the cheap studies (the arm presets, the supervisor cases,
  the rig presets, subsets of the rig's failures and of the sensors) and
  compares them with the committed results, exactly (the compiled loop is deterministic
  and the sensor ideal), so a change that moves one of their numbers (a controller
  default, a preset) fails until ``python -m studies && python studies/render.py``
  regenerates them.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from studies import (
    _results,
    arm_presets,
    render,
    rig_failures,
    rig_presets,
    sensors,
    supervisor_cases,
)

ROOT = Path(__file__).resolve().parents[1]
#: relative tolerance of the smoke check: 0 (exact) on the machine and libraries that wrote
#: the results; another CPU or MuJoCo/numba build may round differently, so a machine can
#: set RHONN_MJ_SMOKE_RTOL (e.g. 1e-9) and says so
SMOKE_RTOL = float(os.environ.get("RHONN_MJ_SMOKE_RTOL", "0"))


def test_rendered_blocks_are_current():
    proc = subprocess.run(
        [sys.executable, "studies/render.py", "--check"], cwd=ROOT, capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr


def test_the_config_reference_is_current():
    proc = subprocess.run(
        [sys.executable, "docs/gen_config_reference.py", "--check"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr


def test_the_config_reference_lists_every_key():
    from dataclasses import fields, is_dataclass

    from rhonn_mj.config import Config
    from rhonn_mj.control.registry import CONTROLLERS

    text = (ROOT / "docs" / "reference" / "config.md").read_text()

    def keys(cls, prefix):
        for f in fields(cls):
            yield prefix + f.name
            probe = f.default_factory() if callable(f.default_factory) else None
            if is_dataclass(probe) and f.name != "controller":
                yield from keys(type(probe), prefix + f.name + ".")

    groups = [f.name for f in fields(Config) if callable(f.default_factory)]
    for group in groups:
        assert f"### `{group}`" in text or group == "controller", group
    expected = [k for k in keys(Config, "") if k not in groups]
    for cls in CONTROLLERS.values():
        expected += list(keys(cls.Config, "controller."))
    missing = [k for k in expected if f"| `{k}` |" not in text]
    assert not missing
    for group in sorted(p for p in (ROOT / "conf").rglob("*") if p.is_dir()):
        for option in group.glob("*.yaml"):
            assert f"| `{option.stem}` |" in text, option


def _page_with_block(tmp_path: Path, block: str = "arm_headline") -> Path:
    page = tmp_path / "page.md"
    page.write_text(f"# page\n\n<!-- results:{block} -->\nold\n<!-- /results -->\n\nafter\n")
    return page


@pytest.fixture
def isolated(tmp_path, monkeypatch):
    """The renderer on one page in tmp_path, with its results directory there too."""
    results = tmp_path / "results"
    results.mkdir()
    shutil.copy(ROOT / "results" / "arm_presets.json", results / "arm_presets.json")
    monkeypatch.setattr(_results, "RESULTS", results)
    page = _page_with_block(tmp_path)
    monkeypatch.setattr(render, "pages", lambda: [page])
    monkeypatch.setattr(render, "ROOT", tmp_path)
    return page, results / "arm_presets.json"


def test_render_fills_a_block_and_check_then_passes(isolated):
    page, _ = isolated
    assert render.main([]) == 0
    text = page.read_text()
    assert "old" not in text and "| `paper_sim1` |" in text and text.endswith("after\n")
    assert render.main(["--check"]) == 0
    page.write_text(text.replace("| `paper_sim1` | off | 0 | **", "| `paper_sim1` | off | 0 | **9"))
    assert render.main(["--check"]) == 1  # a hand edit inside a block


@pytest.mark.parametrize(
    "damage, message",
    [
        (lambda p: p.unlink(), "arm_presets.json: missing"),
        (lambda p: p.write_text(p.read_text()[:200]), "arm_presets.json: not valid JSON"),
        (
            lambda p: p.write_text(json.dumps({**json.loads(p.read_text()), "study": "x"})),
            "holds study 'x'",
        ),
        (
            lambda p: p.write_text(json.dumps({**json.loads(p.read_text()), "complete": False})),
            "incomplete",
        ),
    ],
    ids=["missing", "truncated", "other study", "incomplete"],
)
def test_a_bad_results_file_is_named_and_nothing_is_written(isolated, capsys, damage, message):
    page, results_file = isolated
    before = page.read_text()
    damage(results_file)
    assert render.main([]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and message in err[0], err
    assert page.read_text() == before


def test_an_unknown_or_open_block_is_named(isolated, capsys):
    page, _ = isolated
    page.write_text("<!-- results:nosuch -->\n<!-- /results -->\n")
    assert render.main([]) == 2
    assert "unknown results block 'nosuch'" in capsys.readouterr().err
    page.write_text("<!-- results:arm_table -->\nno end\n")
    assert render.main([]) == 2
    assert "has no closing" in capsys.readouterr().err


@pytest.mark.skipif(not (ROOT / ".git").exists(), reason="needs the git history")
def test_results_from_other_code_are_named_in_one_line():
    data = _results.load("arm_presets")
    first = subprocess.run(
        ["git", "rev-list", "--max-parents=0", "HEAD"], cwd=ROOT, capture_output=True, text=True
    ).stdout.split()[0]
    old = {**data, "provenance": {**data["provenance"], "commit": first, "dirty": False}}
    line = _results.staleness("arm_presets", old, "studies/arm_presets.py")
    assert line and line.startswith("results/arm_presets.json: made at commit") and "\n" not in line


@pytest.mark.slow
@pytest.mark.parametrize(
    "study",
    [arm_presets, supervisor_cases, rig_presets, rig_failures, sensors],
    ids=lambda m: m.NAME,
)
def test_smoke_a_cheap_study_reproduces_its_committed_results(study):
    committed = _results.load(study.NAME)["runs"]
    fresh = study.run(getattr(study, "SMOKE", None))  # all its runs, or its SMOKE subset
    assert _results.differences(committed, fresh, rtol=SMOKE_RTOL) == [], (
        f"the study {study.NAME} no longer reproduces results/{study.NAME}.json: run "
        f"python -m studies.{study.NAME} && python studies/render.py"
    )


def test_smoke_fails_when_a_controller_setting_moves_a_number():
    committed = _results.load("arm_presets")["runs"]
    moved = arm_presets.run(["paper_sim1"], extra=["controller.gamma2=101"])
    diffs = _results.differences(committed, moved)
    assert any(d.startswith("paper_sim1.metrics.rms_tracking_error") for d in diffs), diffs
