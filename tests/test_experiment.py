"""Hydra presets composed and run for a short horizon; bad input; determinism; divergence."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from rhonn_mj.config import register_configs
from rhonn_mj.runners.experiment import build, run

ROOT = Path(__file__).resolve().parents[1]
PRESETS = sorted(p.stem for p in (ROOT / "conf/experiment").glob("*.yaml"))


def _compose(*overrides: str):
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return compose("config", overrides=list(overrides))


def test_default_experiment_is_paper_sim2():
    cfg = _compose()
    assert cfg.name == "paper_sim2"
    assert cfg.controller.supervisor.enabled and cfg.disturbance.kind == "sine"


@pytest.mark.parametrize("preset", PRESETS)
def test_every_preset_runs_a_short_horizon(preset, tmp_path):
    cfg = _compose(f"experiment={preset}", "sim.duration=1.0", "metrics.t_start=0.5")
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "ok"
    assert metrics["control_steps"] == 1000
    saved = json.loads((tmp_path / "metrics.json").read_text())
    for key in (
        "status",
        "rms_tracking_error",
        "max_tracking_error",
        "rms_observer_error",
        "max_abs_u",
        "saturation_fraction",
        "supervisor_active_fraction",
        "control_steps",
        "sim_time_s",
        "loop_wall_s",
    ):
        assert key in saved
    rho = cfg.plant.relative_degree
    assert len(saved["rms_observer_error"]) == rho
    traj = np.load(tmp_path / "trajectory.npz")
    assert traj["time"].shape == (1000,)
    assert all(traj[f"x{i + 1}_hat"].shape == (1000,) for i in range(rho))
    assert (tmp_path / "run.rrd").stat().st_size > 0


def test_recording_off_writes_no_recording(tmp_path):
    run(
        _compose("sim.duration=0.2", "metrics.t_start=0", "recording=off"),
        out_dir=tmp_path,
        quiet=True,
    )
    assert (tmp_path / "metrics.json").exists() and not (tmp_path / "run.rrd").exists()


def _random_run(tmp_path, name, seed):
    """A run with both random sources: sensor noise and turbulence."""
    cfg = _compose(
        "experiment=heli_course",
        "sim.duration=4.0",
        "metrics.t_start=1.0",
        "recording=off",
        "sensor=cheap",
        f"seed={seed}",
    )
    metrics = run(cfg, out_dir=tmp_path / name, quiet=True)
    for key in ("loop_wall_s", "loop_s_per_step"):
        metrics.pop(key)
    return metrics, np.load(tmp_path / name / "trajectory.npz")


def test_same_seed_gives_identical_metrics_and_another_seed_does_not(tmp_path):
    a, traj_a = _random_run(tmp_path, "a", 3)
    b, traj_b = _random_run(tmp_path, "b", 3)
    c, _ = _random_run(tmp_path, "c", 4)
    assert a == b
    np.testing.assert_array_equal(traj_a["y"], traj_b["y"])
    assert a["rms_tracking_error"] != c["rms_tracking_error"]


def test_sensor_noise_and_turbulence_are_independent_streams():
    from rhonn_mj.plant.sensors import SensorConfig, SensorModel
    from rhonn_mj.signals.disturbances import DisturbanceConfig, make_disturbance

    n = 4000
    sensor = SensorModel(SensorConfig(noise_std=1.0), control_period=1e-3, seed=7)
    noise = np.array([sensor(0.0) for _ in range(n)])
    turbulence = make_disturbance(
        DisturbanceConfig(kind="gust", amplitude=0.0, turbulence_std=1.0, turbulence_tau=1e-4),
        seed=7,
    )(np.arange(n) * 1e-3)
    assert abs(np.corrcoef(noise, turbulence)[0, 1]) < 0.1


def test_a_short_run_is_the_start_of_a_long_one(tmp_path):
    """Sensor noise and turbulence do not depend on the run's length: the first 2 s of a
    4 s run and a 2 s run with the same seed are the same, step for step."""
    short = _compose(
        "experiment=heli_course",
        "sim.duration=2.0",
        "metrics.t_start=0",
        "recording=off",
        "sensor=cheap",
        "seed=5",
    )
    run(short, out_dir=tmp_path / "short", quiet=True)
    _, long = _random_run(tmp_path, "long", 5)
    y_short = np.load(tmp_path / "short" / "trajectory.npz")["y"]
    np.testing.assert_array_equal(y_short, long["y"][: y_short.size])


def test_arm_presets_reach_the_targets_of_issue_2(tmp_path):
    """The benchmark of issue 2 on the full 20 s runs (about 0.1 s of loop each)."""
    results = {}
    for preset in ("paper_sim1", "paper_sim1_disturbed", "paper_sim2"):
        results[preset] = run(
            _compose(f"experiment={preset}", "recording=off"), out_dir=tmp_path / preset, quiet=True
        )
    assert results["paper_sim1"]["rms_tracking_error"] <= 5e-3
    assert results["paper_sim1_disturbed"]["rms_tracking_error"] <= 10e-3
    sim2 = results["paper_sim2"]
    assert sim2["max_tracking_error"] < 0.05  # inside M_e after t_start
    assert sim2["rms_tracking_error"] <= results["paper_sim1_disturbed"]["rms_tracking_error"]


def test_an_exception_mid_run_keeps_the_record_and_is_re_raised(tmp_path, monkeypatch):
    from rhonn_mj.plant.mujoco_plant import MujocoPlant

    cfg = _compose("experiment=paper_sim1", "sim.duration=1.0", "metrics.t_start=0.1")
    advance = MujocoPlant.advance

    def failing(self):
        if self.data.time > 0.5:
            raise RuntimeError("actuator driver fault")
        advance(self)

    monkeypatch.setattr(MujocoPlant, "advance", failing)
    with pytest.raises(RuntimeError, match="actuator driver fault"):
        run(cfg, out_dir=tmp_path, quiet=True)
    saved = json.loads((tmp_path / "metrics.json").read_text())
    assert saved["status"] == "error" and "actuator driver fault" in saved["error"]
    assert 400 < np.load(tmp_path / "trajectory.npz")["time"].size < 600
    assert (tmp_path / "run.rrd").exists()


def test_unstable_physics_is_a_divergence_not_a_silent_reset(tmp_path):
    cfg = _compose(
        "experiment=paper_sim1",
        "sim.duration=2.0",
        "metrics.t_start=0",
        "recording=off",
        "disturbance=step",
        "disturbance.amplitude=1e11",
        "disturbance.t_start=1.0",
    )
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "diverged"
    assert metrics["diverged_at"] == pytest.approx(1.0, abs=2e-3)


@pytest.mark.parametrize(
    ("override", "match"),
    [
        ("plant.sensor=elbow_angle", r"plant.sensor.*'elbow_angle'.*shoulder_angle"),
        ("plant.actuator=nope", r"plant.actuator.*'nope'.*shoulder_torque"),
        ("sim.control_period=0.0015", r"sim.control_period.*multiple.*0.001"),
        ("controller.observer_gain=[-5.0,1.0]", r"controller.observer_gain.*eigenvalues"),
        ("controller.control_gain=[100.0,-1.0]", r"controller.control_gain.*eigenvalues"),
        ("controller.gamma2=-1.0", r"controller.gamma2"),
        ("plant.relative_degree=0", r"relative_degree"),
        ("recording.mode=tape", r"recording.mode"),
        ("plant.mjcf=missing.xml", r"plant.mjcf"),
        ("sim.duration=0.0004", r"sim.duration must be at least one control period"),
        ("sim.duration=1.0005", r"sim.duration .* whole number of control periods"),
        ("metrics.t_start=100", r"metrics.t_start must be in \[0, sim.duration"),
        ("recording.chunk_s=0", r"recording.chunk_s must be a finite number > 0"),
        ("recording.scene_fps=inf", r"recording.scene_fps must be a finite number > 0"),
        ("controller.g_init=inf", r"controller.g_init must be a finite number"),
        ("controller.rhonn.terms=[[0,0],[1]]", r"controller.rhonn.terms must be"),
        (
            "disturbance=step disturbance.kind=gust disturbance.gust_duration=9",
            r"disturbance.gust_duration",
        ),
    ],
)
def test_bad_input_is_named_before_the_simulation(override, match):
    with pytest.raises(ValueError, match=match):
        build(_compose(*override.split()))


def test_wrong_type_is_rejected_by_the_schema():
    with pytest.raises(Exception, match="gamma1"):
        _compose("controller.gamma1=fast")


def test_divergence_keeps_the_record(tmp_path):
    # An adaptation gain 1e5 times the preset's: W1 grows without bound within 0.1 s
    # (an observer unstable at the control period is refused before the first step).
    cfg = _compose(
        "experiment=paper_sim1",
        "sim.duration=5.0",
        "metrics.t_start=1",
        "controller.gamma1=1e9",
    )
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "diverged" and metrics["diverged_at"] is not None
    saved = json.loads((tmp_path / "metrics.json").read_text())
    assert saved["status"] == "diverged"
    traj = np.load(tmp_path / "trajectory.npz")
    assert 0 < traj["time"].size < 5000 and str(traj["status"]) == "diverged"
    assert (tmp_path / "run.rrd").exists()
