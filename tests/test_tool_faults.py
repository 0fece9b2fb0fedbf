"""The tools around single runs fail loudly, never silently (issue 18): tuning.

``conf/tune.yaml``'s output directories interpolate the tune preset's name; they used the
``hydra:`` resolver, which the Optuna sweeper and the run callbacks evaluate before Hydra
sets its config, so the documented sweep form failed with a traceback and the one-trial
form dropped its checks (a Hydra callback's exception is only a warning).
"""

from __future__ import annotations

import yaml
from conftest import run_script

SHORT = ("sim.duration=2", "metrics.t_start=1")


def test_tuning_in_its_documented_form_writes_into_the_default_directory(tmp_path):
    proc = run_script(
        "tune.py", "-m", "tune=arm_pid", "hydra.sweeper.n_trials=2", *SHORT, cwd=tmp_path
    )
    assert proc.returncode == 0, proc.stderr
    (sweep,) = (tmp_path / "multirun" / "tune" / "arm_pid").iterdir()
    best = yaml.safe_load((sweep / "optimization_results.yaml").read_text())
    assert set(best["best_params"]) == {"controller.bandwidth", "controller.derivative_filter"}


def test_one_trial_with_a_bad_setting_is_refused_before_it_runs(tmp_path):
    proc = run_script("tune.py", "tune=arm_pid", "controller.bandwidth=-5", *SHORT, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert "controller.bandwidth must be" in proc.stderr
    assert not list(tmp_path.rglob("trial.json"))


def test_a_guard_that_cannot_check_ends_the_run_instead_of_warning(tmp_path):
    proc = run_script("tune.py", "tune=arm_pid", *SHORT, "hydra.run.dir=${oops:x}", cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert "could not be checked" in proc.stderr and "oops" in proc.stderr
    assert not list(tmp_path.rglob("trial.json"))


def test_a_stopped_run_is_written_without_evaluating_the_truth(tmp_path, monkeypatch):
    """SIGTERM leaves a scheduler's grace period (~10 s) to write the record: the true
    f, g (two MuJoCo forward passes per row after the loop, 17 s for 10^6 rows) are
    skipped for a run that was stopped, and the record says NaN."""
    import numpy as np
    import pytest
    from conftest import compose_config

    from rhonn_mj.plant.mujoco_plant import MujocoPlant
    from rhonn_mj.runners.experiment import run
    from rhonn_mj.sim.result import Result

    advance, calls = MujocoPlant.advance, {"n": 0, "truth": 0}

    def interrupted(self):
        calls["n"] += 1
        if calls["n"] == 200:
            raise KeyboardInterrupt
        advance(self)

    def truth(self, x_true):
        calls["truth"] += 1
        return np.zeros(len(x_true)), np.ones(len(x_true))

    monkeypatch.setattr(MujocoPlant, "advance", interrupted)
    monkeypatch.setattr(MujocoPlant, "true_dynamics", truth)
    cfg = compose_config("sim.duration=0.5", "metrics.t_start=0.1", "recording=off")
    with pytest.raises(KeyboardInterrupt):
        run(cfg, out_dir=tmp_path, quiet=True)
    assert calls["truth"] == 0
    result = Result.load_npz(tmp_path / "trajectory.npz")
    assert result.time.size == 199 and np.isnan(result.f_true).all()


def test_a_zero_or_negative_horizon_is_reported_as_itself():
    """It used to be reported as a problem of sensor.delay, a setting nobody touched."""
    import pytest
    from conftest import compose_config

    from rhonn_mj.runners.exit_status import SettingError
    from rhonn_mj.runners.experiment import run

    for duration in ("0", "-1"):
        with pytest.raises(SettingError, match=r"^sim\.duration must be > 0") as info:
            run(compose_config(f"sim.duration={duration}", "recording=off"), quiet=True)
        assert "sensor.delay" not in str(info.value)


def test_a_controller_that_returns_nan_without_raising_diverges():
    """A plug-in need not raise FloatingPointError: the loop's verdict reads the applied
    control too (MuJoCo zeroes a non-finite control, so the plant alone stays finite)."""
    import numpy as np
    from conftest import compose_config

    from rhonn_mj.runners.experiment import build

    setup = build(
        compose_config(
            "experiment=paper_sim1",
            "sim.duration=1",
            "metrics.t_start=0.5",
            "controller=pid",
            "recording=off",
        )
    )
    step, calls = setup.controller.step, {"n": 0}

    def nan_after_100(t, y, reference):
        calls["n"] += 1
        out = step(t, y, reference)
        if calls["n"] > 100:
            setup.controller.outputs[:, 0] = np.nan
            return setup.controller.outputs[:, 0]
        return out

    setup.controller.step = nan_after_100
    result = setup.simulate(compiled=False)
    assert result.status == "diverged"
    assert result.time.size == 101 and np.isclose(result.diverged_at, 0.1)


def test_a_long_stopped_run_is_written_without_its_recording_and_says_so(tmp_path, monkeypatch):
    """A stopped run's rrd of 10^6 rows takes longer to encode than a scheduler's grace
    period: past ``STOPPED_RECORDING_ROWS`` rows only the trajectory (every row) and
    metrics.json are written, and metrics.json says why there is no recording."""
    import json

    import pytest
    from conftest import compose_config

    from rhonn_mj.plant.mujoco_plant import MujocoPlant
    from rhonn_mj.runners import experiment
    from rhonn_mj.sim.result import Result

    advance, calls = MujocoPlant.advance, {"n": 0}

    def interrupted(self):
        calls["n"] += 1
        if calls["n"] == 200:
            raise KeyboardInterrupt
        advance(self)

    monkeypatch.setattr(MujocoPlant, "advance", interrupted)
    monkeypatch.setattr(experiment, "STOPPED_RECORDING_ROWS", 100)
    cfg = compose_config("sim.duration=0.5", "metrics.t_start=0.1", "recording=file")
    with pytest.raises(KeyboardInterrupt):
        experiment.run(cfg, out_dir=tmp_path, quiet=True)
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["status"] == "interrupted" and metrics["outputs"] == ["trajectory.npz"]
    assert metrics["recording"].startswith("not written: the run was stopped")
    assert not list(tmp_path.glob("*.rrd")) and not list(tmp_path.glob(".*.rrd"))
    assert Result.load_npz(tmp_path / "trajectory.npz").time.size == 199
