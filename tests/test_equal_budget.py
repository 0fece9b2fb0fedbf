"""The equal-budget tuning: every preset gets the same trials, the best setting of each
is written to tuned.yaml, and bad budget settings are named before any tuning."""

from __future__ import annotations

import pytest
from omegaconf import OmegaConf

from rhonn_mj.runners.compare import CompareBudget, CompareFamily
from rhonn_mj.runners.equal_budget import load_tuned, run_budget, tune_preset_choices

pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")

FAMILIES = {"rig": CompareFamily(plants=["heli_yaw"]), "arm": CompareFamily()}
SHORT = ["sim.duration=2", "metrics.t_start=1", "tune.plants=[heli_yaw]"]


def test_every_preset_gets_the_budget_and_its_best_setting_is_kept(tmp_path):
    budget = CompareBudget(n_trials=3, sensor="encoder", tune={"rig": ["heli_adrc", "heli_pid"]})
    tuned = run_budget(budget, FAMILIES, out_dir=tmp_path, overrides=SHORT, quiet=True)
    assert load_tuned(tmp_path / "tuned.yaml") == tuned
    entries = tuned["families"]["rig"]
    assert [(e["kind"], e["preset"], e["experiment"]) for e in entries] == [
        ("adrc", "heli_adrc", "heli_course"),
        ("pid", "heli_pid", "heli_course"),
    ]
    for e in entries:
        sweep = tmp_path / e["tune"]
        jobs = sorted(p for p in sweep.iterdir() if p.is_dir())
        assert len(jobs) == 3  # the budget: three trials each
        best = OmegaConf.load(sweep / "optimization_results.yaml")
        assert e["objective"] == best.best_value
        assert e["overrides"] == [f"{k}={v}" for k, v in best.best_params.items()]
        # every trial saw the budget's sensor
        assert all("sensor=encoder" in (j / ".hydra" / "overrides.yaml").read_text() for j in jobs)


@pytest.mark.parametrize(
    ("budget", "message"),
    [
        (CompareBudget(n_trials=0, tune={"rig": ["heli_adrc"]}), "budget.n_trials must be"),
        (CompareBudget(tune={}), "budget.tune is empty"),
        (CompareBudget(tune={"boat": ["heli_adrc"]}), "budget.tune.boat: no such family"),
        (CompareBudget(tune={"rig": ["heli_nosuch"]}), "no tune preset 'heli_nosuch'"),
    ],
)
def test_bad_budget_settings_are_named_before_any_tuning(tmp_path, budget, message):
    with pytest.raises(ValueError, match=message):
        run_budget(budget, FAMILIES, out_dir=tmp_path / "out", quiet=True)
    assert not (tmp_path / "out").exists()


def test_the_shipped_budget_presets_name_their_experiment_and_controller():
    budget = OmegaConf.load("conf/compare.yaml").budget
    for presets in budget.tune.values():
        for name in presets:
            choices = tune_preset_choices(name)
            assert {"experiment", "controller"} <= set(choices)


def test_a_preset_kind_follows_its_defaults():
    from rhonn_mj.runners.equal_budget import preset_kind

    assert preset_kind("heli_adrc_noisy") == "adrc"  # derived from heli_adrc
    assert preset_kind("heli_rhonn_noisy") == "rhonn"
    assert preset_kind("heli_pid") == "pid"
    with pytest.raises(ValueError, match="no controller preset 'nosuch'"):
        preset_kind("nosuch")


def test_a_bad_budget_sensor_is_named_before_any_tuning(tmp_path):
    budget = CompareBudget(sensor="nosuch", tune={"rig": ["heli_adrc"]})
    with pytest.raises(ValueError, match="budget.sensor must be one of .*'encoder'"):
        run_budget(budget, FAMILIES, out_dir=tmp_path / "out", quiet=True)
