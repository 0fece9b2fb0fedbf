"""The sensor model: seeded noise, quantization, suite and MuJoCo-native delay, validation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rhonn_mj.plant.mujoco_plant import MujocoPlant
from rhonn_mj.plant.sensors import SensorConfig, SensorModel

ROOT = Path(__file__).resolve().parents[1]
RIG = ROOT / "models/heli_yaw_rig/heli_yaw_rig.xml"
DT = 1e-3


def _stream(config: SensorConfig, clean, *, seed=0, dt=DT) -> np.ndarray:
    model = SensorModel(config, control_period=dt, seed=seed)
    return np.array([model(float(c)) for c in clean])


def test_same_seed_same_noise_different_seed_different_noise():
    cfg = SensorConfig(noise_std=0.01)
    clean = np.zeros(5000)
    a, b = _stream(cfg, clean, seed=1), _stream(cfg, clean, seed=1)
    c = _stream(cfg, clean, seed=2)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    assert abs(np.corrcoef(a, c)[0, 1]) < 0.1


def test_reset_replays_the_same_noise():
    model = SensorModel(SensorConfig(noise_std=0.01), control_period=DT, seed=4)
    first = [model(0.0) for _ in range(100)]
    model.reset()
    np.testing.assert_array_equal(first, [model(0.0) for _ in range(100)])


def test_noise_std_is_roughly_right_and_zero_mean():
    out = _stream(SensorConfig(noise_std=0.005), np.full(20000, 1.0))
    assert np.std(out) == pytest.approx(0.005, rel=0.05)
    assert np.mean(out) == pytest.approx(1.0, abs=3 * 0.005 / np.sqrt(20000) * 3)


def test_quantization_rounds_to_the_step():
    q = 2 * np.pi / 4096
    clean = np.linspace(-1.0, 1.0, 3001)
    out = _stream(SensorConfig(quantization=q), clean)
    np.testing.assert_allclose(out / q, np.round(out / q), atol=1e-9)
    assert np.max(np.abs(out - clean)) <= q / 2 + 1e-12
    assert len(np.unique(out)) == pytest.approx(2.0 / q, abs=2)


@pytest.mark.parametrize("n", [1, 3, 10])
def test_suite_delay_shifts_by_n_control_periods(n):
    clean = np.arange(50, dtype=float) + 7.0
    out = _stream(SensorConfig(delay=n * 2e-3), clean, dt=2e-3)
    np.testing.assert_array_equal(out[n:], clean[:-n])
    np.testing.assert_array_equal(out[:n], clean[0])  # before any history: first reading


def _rig_readings(sensor: SensorConfig, steps: int = 60) -> np.ndarray:
    plant = MujocoPlant(
        RIG, actuator="tail_rotor", sensor="yaw_angle", relative_degree=3, sensor_model=sensor
    )
    out = np.empty(steps)
    for k in range(steps):
        out[k] = plant.measure()
        plant.actuate(10.0, 2.0)  # full thrust plus a torque: the yaw angle moves
        plant.advance()
    return out


@pytest.mark.parametrize("mode", ["suite", "mujoco"])
def test_delay_shifts_the_plant_reading(mode):
    """5 ms of delay at a 1 ms control period: the reading is the ideal one 5 steps late."""
    ideal = _rig_readings(SensorConfig())
    delayed = _rig_readings(SensorConfig(delay=0.005, delay_mode=mode))
    assert np.ptp(ideal) > 1e-3
    np.testing.assert_allclose(delayed[10:], ideal[5:-5], rtol=1e-6, atol=1e-12)
    assert not np.allclose(delayed[10:], ideal[10:])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"noise_std": -0.1}, r"sensor\.noise_std"),
        ({"quantization": -1e-3}, r"sensor\.quantization"),
        ({"delay": -0.001}, r"sensor\.delay"),
        ({"noise_std": float("inf")}, r"sensor\.noise_std"),
        ({"delay": 0.0015}, r"sensor\.delay.*whole number of control periods"),
        ({"delay_mode": "fpga"}, r"sensor\.delay_mode"),
    ],
)
def test_bad_settings_are_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        SensorModel(SensorConfig(**kwargs), control_period=DT)


def test_mujoco_delay_need_not_be_a_multiple_of_the_control_period():
    SensorModel(SensorConfig(delay=0.0015, delay_mode="mujoco"), control_period=DT)


def test_native_and_suite_delay_agree_over_a_long_closed_loop_run(tmp_path):
    """MuJoCo's time-based delay lookup must not slip a sample as time accumulates
    (it did at t = 8.004 s before the plant asked for delay minus 1e-6 timestep)."""
    from hydra import compose, initialize_config_dir

    from rhonn_mj.config import register_configs
    from rhonn_mj.runners.experiment import run

    register_configs()
    conf = Path(__file__).resolve().parents[1] / "conf"
    ys = []
    for mode in ("suite", "mujoco"):
        with initialize_config_dir(config_dir=str(conf), version_base=None):
            cfg = compose(
                "config",
                overrides=[
                    "experiment=paper_sim1",
                    "sim.duration=10",
                    "recording=off",
                    "sensor.delay=0.005",
                    f"sensor.delay_mode={mode}",
                ],
            )
        run(cfg, out_dir=tmp_path / mode, quiet=True)
        ys.append(np.load(tmp_path / mode / "trajectory.npz")["y"])
    np.testing.assert_array_equal(ys[0], ys[1])
