"""Helicopter yaw presets: every one composes and runs on each rig variant, and the
benchmark (heli_course, one controller per relative degree, unchanged across variants)
reaches the heading accuracy documented in the issue-3 report."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from rhonn_mj.config import register_configs
from rhonn_mj.runners.experiment import run

ROOT = Path(__file__).resolve().parents[1]
PRESETS = sorted(p.stem for p in (ROOT / "conf/experiment").glob("heli_*.yaml"))
VARIANTS = ("heli_yaw_light", "heli_yaw", "heli_yaw_heavy")
RHO = {
    3: ("controller=heli_rho3", "plant.relative_degree=3"),
    2: ("controller=heli_rho2", "plant.relative_degree=2"),
}


def _compose(*overrides: str):
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return compose("config", overrides=list(overrides))


def test_the_heli_presets_exist():
    assert {"heli_course", "heli_sine"} <= set(PRESETS)


@pytest.mark.parametrize("preset", PRESETS)
def test_heli_preset_uses_the_rig_and_its_disturbance(preset):
    cfg = _compose(f"experiment={preset}")
    assert cfg.name == preset
    assert cfg.plant.name == "heli_yaw" and cfg.plant.relative_degree == 3
    assert cfg.disturbance.kind == "gust"
    # the main-rotor reaction torque plus the gust peak stays well inside the tail's
    # +-10 N x 0.75 m = +-7.5 N m
    assert abs(cfg.disturbance.offset) + abs(cfg.disturbance.amplitude) < 0.5 * 7.5
    assert 0 < cfg.metrics.t_start < cfg.sim.duration


@pytest.mark.parametrize("rho", [3, 2])
@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("preset", PRESETS)
def test_heli_preset_runs_briefly_on_every_variant(preset, variant, rho, tmp_path):
    cfg = _compose(
        f"experiment={preset}",
        f"plant={variant}",
        *RHO[rho],
        "recording=off",
        "sim.duration=1.5",
        "metrics.t_start=0.5",
        "metrics.t_start=1.0",
    )
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "ok"
    assert metrics["control_steps"] == 1500
    assert len(metrics["rms_observer_error"]) == rho
    assert math.isfinite(metrics["rms_tracking_error"])


# The benchmark: RMS / max heading error [deg] after metrics.t_start on heli_course, as
# reached by conf/controller/heli_rho{2,3}.yaml (ideal sensor), one setting per relative
# degree for all three variants; bounds = measured + ~15 %. The target is RMS <= 1 deg.
# Six 35 s runs, about 5 s in all, so plain `pytest` runs them too.
BENCHMARK = {  # measured (rms, max): rho 3: 0.105/0.43, 0.127/0.49, 0.274/1.06;
    #                          rho 2: 0.466/1.67, 0.500/1.91, 0.636/2.71
    (3, "heli_yaw_light"): (0.13, 0.50),
    (3, "heli_yaw"): (0.15, 0.60),
    (3, "heli_yaw_heavy"): (0.32, 1.25),
    (2, "heli_yaw_light"): (0.55, 1.95),
    (2, "heli_yaw"): (0.60, 2.20),
    (2, "heli_yaw_heavy"): (0.75, 3.10),
}


@pytest.mark.slow
@pytest.mark.parametrize(("rho", "variant"), list(BENCHMARK))
def test_heli_course_benchmark(rho, variant, tmp_path):
    rms_max, peak_max = BENCHMARK[(rho, variant)]
    cfg = _compose("experiment=heli_course", f"plant={variant}", *RHO[rho], "recording=off")
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "ok"
    rms, peak = (math.degrees(metrics[k]) for k in ("rms_tracking_error", "max_tracking_error"))
    assert rms <= rms_max, f"rms heading error {rms:.3f} deg"
    assert peak <= peak_max, f"max heading error {peak:.3f} deg"
    assert metrics["saturation_fraction"] < 0.01


def test_noisy_sensor_setting_runs_with_the_cheap_sensor(tmp_path):
    cfg = _compose(
        "experiment=heli_course",
        "controller=heli_rho3_noisy",
        "sensor=cheap",
        "sim.duration=1.5",
        "metrics.t_start=0.5",
        "recording=off",
    )
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "ok" and len(metrics["rms_observer_error"]) == 3
