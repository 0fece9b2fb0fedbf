"""The compiled closed loop gives the Python reference loop's numbers, bit for bit.

On the arm (paper_sim2) and the rig (heli_course), with the ideal, encoder and cheap
sensors (and the cheap sensor's delay in the suite's buffer over more than one noise
block), for every controller kind with a compiled step: the record (y, the truth, every
output column), the status, the plant's and the sensor model's state after the run,
and the controller's state after the run are equal; the recording hook sees the same
states at the same steps; a run that diverges (controller non-finite, physics unstable)
stops at the same step. A plant whose methods are patched runs the Python loop.
"""

from __future__ import annotations

import ctypes

import mujoco
import numba
import numpy as np
import pytest
from conftest import compose_config

from rhonn_mj.plant import mujoco_c
from rhonn_mj.plant.batch_plant import BatchPlant, compiled_surface
from rhonn_mj.plant.mujoco_plant import MujocoPlant
from rhonn_mj.runners.experiment import build
from rhonn_mj.sim import loop as loop_module
from rhonn_mj.sim.compiled_loop import simulate_batch
from rhonn_mj.sim.protocols import SATURATED, U

ARM = {"pid": "pid", "adrc": "adrc", "hgo_fl": "hgo_fl", "rhonn": "rhonn_supervised"}
RIG = {"pid": "heli_pid", "adrc": "heli_adrc", "hgo_fl": "heli_hgo_fl", "rhonn": "heli_rho3"}
CASES = [
    pytest.param(experiment, preset, sensor, id=f"{experiment}-{preset}-{sensor}")
    for experiment, presets in (("paper_sim2", ARM), ("heli_course", RIG))
    for preset in presets.values()
    for sensor in ("ideal", "encoder", "cheap")
]


def _setup(*overrides):
    return build(compose_config(*overrides, "recording=off", "metrics.t_start=0"))


def _plant_state(plant: MujocoPlant) -> dict:
    d, sm = plant.data, plant.sensor_model
    return {
        "qpos": d.qpos.copy(),
        "qvel": d.qvel.copy(),
        "act": d.act.copy(),
        "qacc": d.qacc.copy(),
        "sensordata": d.sensordata.copy(),
        "time": d.time,
        "sensor_k": sm._k,
        "sensor_buffer": sm._buffer.copy(),
        "sensor_noise": sm._noise.copy(),
        "rng": sm._rng.bit_generator.state,
    }


def _controller_state(controller) -> list[np.ndarray]:
    _, args = controller.kernel_args()
    return [np.array(a, copy=True) for a in args]


def _both(setup, **kwargs):
    """The Python run and the compiled run, each with the plant's and the controller's
    state after it."""
    out = []
    for compiled in (False, True):
        result = setup.simulate(truth=False, compiled=compiled, **kwargs)
        out.append((result, _plant_state(setup.plant), _controller_state(setup.controller)))
    return out


def _assert_same(python, fast):
    (a, pa, ca), (b, pb, cb) = python, fast
    assert (a.status, a.diverged_at) == (b.status, b.diverged_at)
    for name in ("time", "y", "x_true", "outputs", "reference", "disturbance"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    for key in pa:
        if key == "rng":
            assert pa[key] == pb[key]
        else:
            np.testing.assert_array_equal(pa[key], pb[key], err_msg=key)
    for x, z in zip(ca, cb, strict=True):
        np.testing.assert_array_equal(x, z)


@pytest.mark.parametrize(("experiment", "preset", "sensor"), CASES)
def test_the_compiled_loop_gives_the_python_loops_numbers(experiment, preset, sensor):
    setup = _setup(
        f"experiment={experiment}", f"controller={preset}", f"sensor={sensor}", "sim.duration=2"
    )
    python, fast = _both(setup)
    assert python[0].status == "ok" and python[0].time.size == 2000
    _assert_same(python, fast)


@pytest.mark.parametrize("controller", ["heli_adrc", "heli_rho3_noisy"])
def test_noise_quantization_and_the_suite_delay_over_noise_blocks_and_hooks(controller):
    """The cheap sensor with its 5 ms delay in the suite's buffer, over 5 s (two noise
    blocks of 4096 steps), stretches of 20 steps between the hook's calls: the hook is
    called at the same steps with the same plant state."""
    setup = _setup(
        "experiment=heli_course",
        f"controller={controller}",
        "sensor=cheap",
        "sensor.delay_mode=suite",
        "sim.duration=5",
    )
    seen = {False: [], True: []}
    runs = []
    for compiled in (False, True):

        def hook(k, compiled=compiled):
            d = setup.plant.data
            seen[compiled].append((k, d.time, d.qpos.copy(), d.qvel.copy()))

        result = setup.simulate(truth=False, compiled=compiled, hook=hook, hook_every=20)
        runs.append((result, _plant_state(setup.plant), _controller_state(setup.controller)))
    _assert_same(*runs)
    assert len(seen[False]) == 5000 // 20 + 1
    for (k1, t1, q1, v1), (k2, t2, q2, v2) in zip(seen[False], seen[True], strict=True):
        assert (k1, t1) == (k2, t2)
        np.testing.assert_array_equal(q1, q2)
        np.testing.assert_array_equal(v1, v2)


def test_a_controller_going_non_finite_stops_both_loops_at_the_same_step():
    # f0 cancels in the nominal loop, but u = (-f0 + ...) / g0 overflows at the first step
    setup = _setup(
        "experiment=paper_sim2", "controller=hgo_fl", "controller.f0=1.7e308", "controller.g0=0.5"
    )
    python, fast = _both(setup)
    assert python[0].status == "diverged" and python[0].time.size == 1
    _assert_same(python, fast)


def test_unstable_physics_stops_both_loops_at_the_same_step():
    setup = _setup(  # a torque MuJoCo calls unstable (|qacc| > 1e10) from t = 0.25 s
        "experiment=paper_sim2",
        "controller=pid",
        "disturbance=step",
        "disturbance.amplitude=1e12",
        "disturbance.t_start=0.25",
        "sim.duration=1",
    )
    python, fast = _both(setup)
    a = python[0]
    assert a.status == "diverged" and a.time.size == 251
    _assert_same(python, fast)


def test_setup_simulate_picks_the_compiled_loop_when_it_can(monkeypatch):
    calls = []
    original = loop_module.run_compiled

    def counting(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(loop_module, "run_compiled", counting)
    _setup("experiment=paper_sim2", "controller=pid", "sim.duration=0.5").simulate(truth=False)
    assert calls  # a controller with a compiled step, the plant's own surface
    oracle = _setup("experiment=paper_sim2", "controller=computed_torque", "sim.duration=0.5")
    calls.clear()
    assert oracle.simulate(truth=False).status == "ok" and not calls  # no compiled step
    with pytest.raises(ValueError, match="no compiled loop"):
        oracle.simulate(truth=False, compiled=True)


def test_a_plant_with_patched_methods_runs_the_python_loop(monkeypatch):
    setup = _setup("experiment=paper_sim2", "controller=pid", "sim.duration=0.5")
    assert compiled_surface(setup.plant)
    advance = MujocoPlant.advance
    count = {"n": 0}

    def counted(self):
        count["n"] += 1
        advance(self)

    monkeypatch.setattr(MujocoPlant, "advance", counted)
    assert not compiled_surface(setup.plant)
    setup.simulate(truth=False)
    assert count["n"] == 500


def test_the_mjdata_offsets_are_those_of_time_and_the_instability_warnings():
    model = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")
    data = mujoco.MjData(model)
    t_off, w_off = mujoco_c.data_offsets()
    data.time = 12.5
    assert ctypes.c_double.from_address(data._address + t_off).value == 12.5
    for w, off in zip(mujoco_c.INSTABILITY_WARNINGS, w_off, strict=True):
        data.warning[int(w)].number = 7
        assert ctypes.c_int.from_address(data._address + off).value == 7


# -- groups of rows: a row that goes non-finite is found exactly -------------------------
@numba.njit(cache=True)
def _bomb_rows(y, ref, args, lo, hi):  # pragma: no cover - compiled
    """A test controller: u = -y + y_d; row i goes non-finite at its step bomb[i]."""
    bomb, count, out = args
    ok = True
    for i in range(lo, hi):
        u = ref[0, 0] - y[i]
        if count[i] == bomb[i]:
            u = np.nan
            ok = False
        count[i] += 1.0
        out[i, 0] = u
        out[i, 1] = 0.0
    return ok


class _Bomb:
    kind = "bomb"
    signals = (U, SATURATED)

    def __init__(self, bomb):
        self.nsim = len(bomb)
        self.bomb = np.asarray(bomb, dtype=float)
        self.count = np.zeros(self.nsim)
        self.outputs = np.zeros((self.nsim, 2))

    def reset(self):
        self.count[:] = 0.0
        self.outputs[:] = 0.0

    def kernel_args(self):
        return _bomb_rows, (self.bomb, self.count, self.outputs)


@pytest.mark.parametrize("group", [1, 4, 16])
def test_a_row_going_non_finite_inside_a_group_stops_alone(group):
    setup = _setup("experiment=paper_sim1", "sim.duration=0.3")
    bombs = [-1, 40, -1, -1, 0, 299, 7, -1, 40, -1, -1, 150]
    plants = [_setup("experiment=paper_sim1", "sim.duration=0.3").plant for _ in bombs]
    run = simulate_batch(
        BatchPlant(plants),
        _Bomb(bombs),
        reference=setup.reference,
        disturbance=setup.disturbance,
        group=group,
    )
    for i, bomb in enumerate(bombs):
        single = simulate_batch(
            BatchPlant([plants[i]]),
            _Bomb([bomb]),
            reference=setup.reference,
            disturbance=setup.disturbance,
        )
        k = int(single.stop[0])
        assert k == (300 if bomb < 0 else bomb + 1) == run.stop[i]
        assert run.status[i] == ("ok" if bomb < 0 else "diverged")
        np.testing.assert_array_equal(run.y[i, :k], single.y[0, :k])
        np.testing.assert_array_equal(run.outputs[i, :k], single.outputs[0, :k])
        np.testing.assert_array_equal(run.x_true[i, :k], single.x_true[0, :k])
