"""Errors Hydra finds while composing the config are bad settings: exit status 2, named.

Hydra's own handler prints them and exits 1, which in this suite's scheme means
"diverged" (rhonn_mj.runners.exit_status.EXIT_CODES); every entry point is wrapped by
:func:`rhonn_mj.runners.exit_status.hydra_exit_status`.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from conftest import ROOT, run_script
from hydra._internal.utils import run_and_report  # Hydra's handler, as hydra.main calls it
from hydra.errors import ConfigCompositionException

from rhonn_mj.runners.exit_status import SettingError, hydra_exit_status

# (override, what the message must name): one of each kind of composition error
KINDS = [
    ("sim.durationn=3", "'sim.durationn'"),  # a key that does not exist
    ("controller=nosuch", "'controller=nosuch'"),  # an unknown config group option
    ("sim.duration=[1,", "'sim.duration=[1,'"),  # a malformed override
    ("sim.duration=", "'sim.duration'"),  # an empty value for a float
    ("sim.duration=abc", "'sim.duration'"),  # a type mismatch against the schema
]


def _assert_named_setting_error(proc, named):
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith(f"error: bad setting {named}"), proc.stderr


@pytest.mark.parametrize("script", ["run.py", "fleet.py"])
@pytest.mark.parametrize(("override", "named"), KINDS, ids=[k[0] for k in KINDS])
def test_a_config_hydra_cannot_compose_exits_2_naming_the_setting(
    tmp_path, script, override, named
):
    out = tmp_path / "r"
    proc = run_script(script, override, f"hydra.run.dir={out}", cwd=tmp_path, timeout=120)
    _assert_named_setting_error(proc, named)
    assert not out.exists()  # nothing written


@pytest.mark.parametrize("script", ["compare.py", "tune.py", "equal_budget.py"])
def test_the_other_entry_points_too(tmp_path, script):
    key = "sim.durationn" if script == "tune.py" else "sensorss"  # the others: compare.yaml
    proc = run_script(script, f"{key}=3", f"hydra.run.dir={tmp_path / 'r'}", cwd=tmp_path)
    _assert_named_setting_error(proc, f"'{key}'")


def test_in_a_sweep_a_job_hydra_cannot_compose_exits_2(tmp_path):
    sweep = tmp_path / "m"
    proc = run_script(
        "run.py",
        "-m",
        "sim.duration=0.2,abc",
        "metrics.t_start=0.1",
        "recording=off",
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
    )
    _assert_named_setting_error(proc, "'sim.duration'")
    assert not list(sweep.rglob("metrics.json"))  # Hydra composes every job's config first


def test_with_hydra_full_error_the_traceback_and_still_2(tmp_path):
    proc = subprocess.run(
        [sys.executable, str(ROOT / "experiments/run.py"), "sim.durationn=3"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=dict(os.environ, HYDRA_FULL_ERROR="1"),
        timeout=120,
    )
    assert proc.returncode == 2 and "Traceback" in proc.stderr
    assert "ConfigCompositionException" in proc.stderr
    assert proc.stderr.strip().splitlines()[-1].startswith("error: bad setting 'sim.durationn'")


@pytest.mark.parametrize("arg", ["nosuchkey=1", "experiment=nosuch", "repeats=0"])
def test_the_bench_exits_2_with_one_line_on_a_bad_setting(arg, tmp_path):
    """experiments/bench.py composes its config itself (no hydra.main), and says the same."""
    proc = subprocess.run(
        [sys.executable, str(ROOT / "experiments/bench.py"), arg],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in proc.stderr


# in process: Hydra's handler as hydra.main runs everything under it


def _through_hydra(exc: BaseException):
    def raising():
        raise exc

    return hydra_exit_status(lambda: run_and_report(raising))


@pytest.mark.parametrize(
    ("exc", "code"),
    [
        (ConfigCompositionException("Could not override 'x'."), 2),
        (SettingError("controller.gamma1 must be >= 0"), 2),
        (RuntimeError("a bug"), 3),  # an error, not "diverged"
    ],
)
def test_what_hydras_handler_reports_gets_its_status(exc, code, capsys):
    with pytest.raises(SystemExit) as info:
        _through_hydra(exc)()
    assert info.value.code == code


@pytest.mark.parametrize("code", [0, 1, 2, 130])
def test_the_tasks_own_exit_passes_unchanged(code):
    def task():
        try:
            raise ConfigCompositionException("handled by the task")
        except ConfigCompositionException:
            sys.exit(code)  # raised while handling an exception, but not by Hydra

    with pytest.raises(SystemExit) as info:
        hydra_exit_status(lambda: run_and_report(task))()
    assert info.value.code == code
