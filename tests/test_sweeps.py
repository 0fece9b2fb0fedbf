"""Sweeps beyond one process and tuning with a fixed budget.

- the joblib launcher (2 workers) and the submitit local executor give the numbers of the
  serial sweep, and a sweep through either still exits with the worst job's status and
  lists the jobs that did not end ok (RunGuard reads the workers' job_status.json);
- conf/hydra/launcher/slurm.yaml composes and its settings are valid sbatch options;
- a launcher or sweeper plugin that is not installed is named with its package;
- experiments/tune.py: Optuna's budget of trials over plants x seeds, the objective and
  its penalty, the same trials through joblib; bad input named before any simulation.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import pytest
import yaml
from conftest import ROOT, run_script
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from rhonn_mj.runners.exit_status import EXIT_CODES, JOB_STATUS_FILE, SettingError
from rhonn_mj.runners.tune import (
    TRIAL_FILE,
    TuneGuard,
    check_plugins,
    check_preset,
    check_tune,
    objective,
    register_tune_configs,
    run_trial,
)

#: The 4-job sweep of the README: two gains x two seeds (the cheap sensor's noise is
#: drawn from the seed, so every job differs).
SWEEP = (
    "experiment=paper_sim1",
    "controller.control_gain=[2500,100],[900,60]",
    "seed=0,1",
    "sensor=cheap",
    "sim.duration=1",
    "metrics.t_start=0.5",
    "recording=off",
)
#: Wall-clock keys differ from process to process.
WALL = {"loop_wall_s", "loop_s_per_step"}
LAUNCHERS = {
    "joblib": ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"],
    "submitit_local": ["hydra/launcher=submitit_local"],
}


def _metrics(sweep: Path) -> dict[int, dict]:
    return {
        int(p.parent.name): {k: v for k, v in json.loads(p.read_text()).items() if k not in WALL}
        for p in sweep.glob("*/metrics.json")
    }


def test_launchers_give_the_serial_numbers(tmp_path):
    runs = {}
    for name, launcher in {"serial": [], **LAUNCHERS}.items():
        sweep = tmp_path / name
        proc = run_script(
            "run.py", "-m", *SWEEP, *launcher, f"hydra.sweep.dir={sweep}", cwd=tmp_path
        )
        assert proc.returncode == 0, proc.stderr[-3000:]
        runs[name] = _metrics(sweep)
    serial = runs.pop("serial")
    assert sorted(serial) == [0, 1, 2, 3]
    assert all(m["status"] == "ok" for m in serial.values())
    assert len({m["rms_tracking_error"] for m in serial.values()}) == 4
    for name, metrics in runs.items():
        assert metrics == serial, name


@pytest.mark.parametrize("launcher", sorted(LAUNCHERS))
def test_a_parallel_sweep_exits_with_the_worst_job(tmp_path, launcher):
    # job 0 diverges (a bound no run meets), job 1 is a bad setting (t_start past the
    # horizon): the sweep runs both, lists both, exits with the worse status (2)
    sweep = tmp_path / "sweep"
    proc = run_script(
        "run.py",
        "-m",
        "metrics.t_start=0.1,0.5",
        "metrics.divergence_bound=1e-9",
        "sim.duration=0.2",
        "recording=off",
        *LAUNCHERS[launcher],
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
    )
    assert proc.returncode == EXIT_CODES["setting"], proc.stderr[-3000:]
    assert "2 job(s) did not end ok" in proc.stderr
    assert "#0 diverged: metrics.t_start=0.1 metrics.divergence_bound=1e-09" in proc.stderr
    assert "#1 setting: metrics.t_start=0.5" in proc.stderr
    statuses = {
        int(p.parent.parent.name): json.loads(p.read_text())["status"]
        for p in sweep.glob(f"*/{JOB_STATUS_FILE}")
    }
    assert statuses == {0: "diverged", 1: "setting"}


def test_the_slurm_launcher_config_gives_valid_sbatch_options(tmp_path, monkeypatch):
    import submitit
    from hydra.utils import instantiate
    from hydra_plugins.hydra_submitit_launcher.config import BaseQueueConf
    from submitit.slurm import slurm

    register_tune_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        cfg = compose(
            "config",
            overrides=["hydra/launcher=slurm", "hydra.launcher.partition=debug"],
            return_hydra_config=True,
        )
    launcher_cfg = OmegaConf.to_container(cfg.hydra.launcher, resolve=False)
    assert launcher_cfg["_target_"].endswith("SlurmLauncher")
    assert (launcher_cfg["timeout_min"], launcher_cfg["cpus_per_task"]) == (60, 1)
    launcher_cfg["submitit_folder"] = str(tmp_path / "%j")
    launcher_cfg["name"] = "run"
    launcher = instantiate(launcher_cfg)
    # what the plugin's launch() hands submitit (hydra_submitit_launcher 1.2), on a
    # machine without SLURM
    params = dict(launcher.params)
    init = {
        "folder": params.pop("submitit_folder"),
        "slurm_max_num_timeout": params.pop("max_num_timeout"),
    }
    monkeypatch.setattr(slurm.SlurmExecutor, "affinity", classmethod(lambda cls: 1))
    executor = submitit.AutoExecutor(cluster="slurm", **init)
    base = set(OmegaConf.structured(BaseQueueConf).keys())
    executor.update_parameters(**{k if k in base else f"slurm_{k}": v for k, v in params.items()})
    script = executor._executor._make_submission_file_text("python job.py", "uid")
    for option in ("--partition=debug", "--time=60", "--cpus-per-task=1", "--mem=2GB"):
        assert f"#SBATCH {option}\n" in script


def test_a_missing_plugin_is_named_with_its_package(tmp_path):
    # hydra_plugins.hydra_submitit_launcher made unimportable, as on a machine without it
    code = (
        "import runpy, sys; sys.modules['hydra_plugins.hydra_submitit_launcher'] = None; "
        f"sys.argv = ['run.py', '-m', 'hydra/launcher=slurm', 'hydra.sweep.dir={tmp_path}/s']; "
        f"runpy.run_path({str(ROOT / 'experiments' / 'run.py')!r}, run_name='__main__')"
    )
    import subprocess

    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == EXIT_CODES["setting"], proc.stderr[-2000:]
    assert "hydra/launcher=slurm needs the Hydra plugin 'hydra-submitit-launcher'" in proc.stderr
    assert "pip install hydra-submitit-launcher" in proc.stderr
    assert not (tmp_path / "s").exists()


def test_check_plugins(monkeypatch):
    import rhonn_mj.runners.tune as tune

    check_plugins(["hydra/launcher=joblib", "hydra/sweeper=optuna", "hydra/launcher=basic"])
    monkeypatch.setattr(tune, "_installed", lambda module: False)
    check_plugins(["hydra/launcher=basic", "hydra/launcher=my_own"])  # left to Hydra
    with pytest.raises(SettingError, match="pip install hydra-joblib-launcher"):
        check_plugins(["x=1", "hydra/launcher=joblib"])
    with pytest.raises(SettingError, match="hydra/sweeper=optuna .* hydra-optuna-sweeper"):
        check_plugins([], needed=[("hydra/sweeper", "optuna")])
    check_plugins(["hydra/sweeper=basic"], needed=[("hydra/sweeper", "optuna")])
    with pytest.raises(
        SettingError,
        match="no preset 'nope'; known: arm_adrc, arm_hgo_fl, arm_pid, arm_rhonn, heli_adrc",
    ):
        check_preset(["tune=nope"], ROOT / "conf")


# --------------------------------------------------------------------------- tuning

TUNE_SHORT = ("sim.duration=2", "metrics.t_start=1")


def _compose_tune(*overrides: str, hydra: bool = False):
    register_tune_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return compose("tune", overrides=list(overrides), return_hydra_config=hydra)


def _composer():
    """compose(overrides) of the tune config, outside a Hydra app."""

    def composer(overrides):
        return _compose_tune(*overrides)

    return composer


def _trials(sweep: Path) -> dict[int, dict]:
    return {int(p.parent.name): json.loads(p.read_text()) for p in sweep.glob(f"*/{TRIAL_FILE}")}


def test_tuning_spends_the_budget_and_reports_the_best(tmp_path):
    args = (
        "-m",
        "tune=heli_adrc",
        *TUNE_SHORT,
        "tune.plants=[heli_yaw_light,heli_yaw_heavy]",
        "tune.seeds=[0,1]",
        "hydra.sweeper.n_trials=4",
        "hydra.sweeper.n_jobs=2",
    )
    found = {}
    for name, launcher in {"serial": [], "joblib": LAUNCHERS["joblib"]}.items():
        sweep = tmp_path / name
        proc = run_script("tune.py", *args, *launcher, f"hydra.sweep.dir={sweep}", cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr[-3000:]
        trials = _trials(sweep)
        assert sorted(trials) == [0, 1, 2, 3]  # the budget
        for trial in trials.values():
            assert [(r["plant"], r["seed"]) for r in trial["runs"]] == [
                ("heli_yaw_light", 0),
                ("heli_yaw_light", 1),
                ("heli_yaw_heavy", 0),
                ("heli_yaw_heavy", 1),
            ]
            assert all(r["status"] == "ok" for r in trial["runs"])
            assert trial["objective"] == pytest.approx(
                sum(r["rms_tracking_error"] for r in trial["runs"]) / 4
            )
            bw = trial["params"]["controller.controller_bandwidth"]
            assert 2 <= bw <= 20
            assert 30 <= trial["params"]["controller.observer_bandwidth"] <= 300
        best = yaml.safe_load((sweep / "optimization_results.yaml").read_text())
        assert best["best_value"] == min(t["objective"] for t in trials.values())
        found[name] = {n: (t["params"], t["objective"]) for n, t in trials.items()}
    assert found["joblib"] == found["serial"]  # same sampler seed, same trials, same numbers


def test_a_search_key_that_is_no_setting_is_named_before_any_simulation(tmp_path):
    sweep = tmp_path / "sweep"
    proc = run_script(
        "tune.py",
        "-m",
        "tune=heli_adrc",
        "controller.no_such_gain=interval(1,2)",
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
    )
    assert proc.returncode == EXIT_CODES["setting"], proc.stderr[-2000:]
    assert (
        "error: hydra.sweeper.params: controller.no_such_gain is not a setting of the run "
        "(controller kind 'adrc'); the settings of controller are: kind, u_min, u_max, "
        "controller_bandwidth, observer_bandwidth, b0"
    ) in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not list(sweep.glob("*/.hydra")) and not list(sweep.glob(f"*/{TRIAL_FILE}"))


@pytest.mark.parametrize(
    ("overrides", "space", "message"),
    [
        (
            (),
            {"controller.no_such_gain": ["1.0", "2.0"]},
            "controller.no_such_gain is not a setting",
        ),
        ((), {"tune.penalty": ["1.0"]}, "tune.penalty is not a setting of the run"),
        ((), {"controller.b0": ["a"]}, "controller.b0=a: .*could not be converted to Float"),
        (
            (),
            {"controller.observer_bandwidth": ["-1.0", "3.0"]},
            "controller.observer_bandwidth=-1.0: controller.observer_bandwidth must be",
        ),
        (
            ("tune.plants=[heli_yaw,heli_yawn]",),
            {},
            "tune.plants: plant=heli_yawn: .*Could not find 'plant/heli_yawn'.* heli_yaw_heavy",
        ),
        (("tune.plants=[]",), {}, "tune.plants is empty"),
        (("tune.objective=median",), {}, "tune.objective must be one of mean, max"),
        (("tune.penalty=5",), {}, "tune.penalty must be finite and above"),
        (("tune.seeds=[-1]",), {}, "tune.seeds must be"),
    ],
)
def test_check_tune_names_bad_input(overrides, space, message):
    cfg = _compose_tune("tune=heli_adrc", *overrides)
    with pytest.raises(SettingError, match=message):
        check_tune(cfg, _composer(), overrides=["tune=heli_adrc", *overrides], space=space)


def test_check_tune_reads_the_preset_search_space():
    cfg = _compose_tune("tune=arm_pid", hydra=True)
    check_tune(cfg, _composer(), overrides=["tune=arm_pid"])  # the shipped space builds
    cfg = _compose_tune("tune=arm_pid", "+hydra.sweeper.params.x='interval(1,2)'", hydra=True)
    with pytest.raises(SettingError, match="hydra.sweeper.params: x is not a setting"):
        check_tune(cfg, _composer(), overrides=["tune=arm_pid"])


def test_every_tune_preset_checks_and_runs_a_trial(tmp_path):
    for preset in sorted(p.stem for p in (ROOT / "conf" / "tune").glob("*.yaml")):
        overrides = [f"tune={preset}", *TUNE_SHORT, "tune.seeds=[0]"]
        cfg = _compose_tune(*overrides, hydra=True)
        check_tune(cfg, _composer(), overrides=overrides)
        value, summary = run_trial(
            cfg,
            _composer(),
            overrides=overrides,
            out_dir=tmp_path / preset,
            quiet=True,
            space_keys=list(cfg.hydra.sweeper.params),
        )
        assert summary["runs_not_ok"] == 0, (preset, summary["runs"])
        assert math.isfinite(value) and value < 1.0
        assert json.loads((tmp_path / preset / TRIAL_FILE).read_text())["objective"] == value
        assert set(summary["params"]) == set(cfg.hydra.sweeper.params)


def test_a_run_that_diverges_or_cannot_be_built_scores_the_penalty():
    overrides = ["tune=heli_adrc", *TUNE_SHORT, "tune.plants=[heli_yaw_light,heli_yaw]"]
    cfg = _compose_tune(*overrides)
    value, summary = run_trial(
        cfg,
        _composer(),
        overrides=[*overrides, "metrics.divergence_bound=1e-9"],
        out_dir=None,
        quiet=True,
    )
    assert [r["status"] for r in summary["runs"]] == ["diverged", "diverged"]
    assert value == 1000.0
    value, summary = run_trial(
        cfg,
        _composer(),
        overrides=[*overrides, "controller.controller_bandwidth=-2"],
        out_dir=None,
        quiet=True,
    )
    assert [r["status"] for r in summary["runs"]] == ["setting", "setting"]
    assert "controller.controller_bandwidth must be" in summary["runs"][0]["message"]
    assert value == 1000.0
    # max: one run at the penalty makes the trial the penalty; mean: its share
    assert objective([0.1, 1000.0], "max") == 1000.0
    assert objective([0.1, 1000.0], "mean") == pytest.approx(500.05)


def test_a_directory_with_a_tuning_result_is_refused(tmp_path, capsys):
    sweep = tmp_path / "sweep"
    (sweep / "0").mkdir(parents=True)
    (sweep / "0" / TRIAL_FILE).write_text("{}")
    cfg = OmegaConf.create({"overwrite": False, "hydra": {"sweep": {"dir": str(sweep)}}})
    with pytest.raises(SystemExit) as exc:
        TuneGuard().on_multirun_start(cfg)
    assert exc.value.code == EXIT_CODES["setting"]
    assert "already holds a tuning result (0/trial.json)" in capsys.readouterr().err
