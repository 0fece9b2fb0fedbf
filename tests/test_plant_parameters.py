"""The named physical parameters of MujocoPlant change the dynamics as physics predicts.

Each parameter is applied through MjSpec by :class:`rhonn_mj.plant.mujoco_plant.MujocoPlant`; the
checks read MuJoCo's own force decomposition after ``mj_forward`` on the plant's model
(``qacc`` is the explicit continuous-time acceleration, README of the rig):

    J qacc = L k act - c qvel - F_c sgn(qvel) + d,     act' = (ctrl - act) / tau
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from rhonn_mj.config import register_configs
from rhonn_mj.plant.mujoco_plant import MujocoPlant

ROOT = Path(__file__).resolve().parents[1]
RIG = ROOT / "models/heli_yaw_rig/heli_yaw_rig.xml"
ARM = ROOT / "models/single_link_arm/single_link_arm.xml"
ARM_LENGTH = 0.75  # tail moment arm L [m]
VARIANTS = ("heli_yaw_light", "heli_yaw", "heli_yaw_heavy")


def _rig(**parameters) -> MujocoPlant:
    return MujocoPlant(
        RIG, actuator="tail_rotor", sensor="yaw_angle", relative_degree=3, parameters=parameters
    )


def _forward(plant: MujocoPlant, *, act=0.0, ctrl=0.0, qvel=0.0):
    m, d = plant.model, plant.data
    d.act[m.actuator_actadr[plant.actuator_id]] = act
    d.ctrl[plant.actuator_id] = ctrl
    d.qvel[plant.dof] = qvel
    mujoco.mj_forward(m, d)
    return d


@pytest.mark.parametrize("inertia", [0.1, 0.2, 0.4, 0.8])
def test_yaw_inertia_scales_the_acceleration_inversely(inertia):
    """Same thrust, J doubled -> yaw acceleration halved: qacc = L act / J."""
    plant = _rig(yaw_inertia=inertia, yaw_damping=0.0, bearing_friction=0.0)
    d = _forward(plant, act=2.0)
    assert d.qacc[plant.dof] == pytest.approx(ARM_LENGTH * 2.0 / inertia, rel=1e-9)
    assert plant.model.dof_M0[plant.dof] == pytest.approx(inertia, rel=1e-12)


def test_doubling_inertia_halves_the_acceleration():
    a = _forward(_rig(yaw_inertia=0.2), act=3.0, qvel=1.0).qacc[0]
    b = _forward(_rig(yaw_inertia=0.4), act=3.0, qvel=1.0).qacc[0]
    assert a / b == pytest.approx(2.0, rel=1e-9)


@pytest.mark.parametrize("damping", [0.0, 0.1, 0.4])
def test_yaw_damping_is_a_viscous_torque(damping):
    """qfrc_passive = -c qvel; with no thrust and no friction, qacc = -c qvel / J."""
    plant = _rig(yaw_inertia=0.2, yaw_damping=damping, bearing_friction=0.0)
    d = _forward(plant, qvel=1.5)
    assert d.qfrc_passive[plant.dof] == pytest.approx(-damping * 1.5, abs=1e-12)
    assert d.qacc[plant.dof] == pytest.approx(-damping * 1.5 / 0.2, abs=1e-9)


@pytest.mark.parametrize("friction", [0.02, 0.1])
def test_bearing_friction_is_the_sliding_friction_torque(friction):
    """While sliding, frictionloss opposes the motion with exactly F_c."""
    plant = _rig(yaw_inertia=0.2, yaw_damping=0.0, bearing_friction=friction)
    for v in (0.8, -0.8):
        d = _forward(plant, qvel=v)
        assert d.qfrc_constraint[plant.dof] == pytest.approx(-np.sign(v) * friction, rel=1e-3)
        assert d.qacc[plant.dof] == pytest.approx(-np.sign(v) * friction / 0.2, rel=1e-3)
    assert plant.model.dof_frictionloss[plant.dof] == pytest.approx(friction)


def test_bearing_friction_holds_the_rig_below_breakaway():
    """A torque below F_c barely moves the rig from rest; above it, it accelerates."""
    speeds = {}
    for torque in (0.05, 0.2):
        plant = _rig(yaw_inertia=0.2, yaw_damping=0.0, bearing_friction=0.1)
        for _ in range(200):
            plant.actuate(0.0, torque)
            plant.advance()
        speeds[torque] = abs(plant.data.qvel[plant.dof])
    assert speeds[0.05] < 1e-2
    assert speeds[0.2] == pytest.approx((0.2 - 0.1) / 0.2 * 0.2, rel=0.05)  # (d - F_c)/J t


@pytest.mark.parametrize("lag", [0.05, 0.15, 0.3])
def test_tail_lag_is_the_filter_time_constant(lag):
    """act' = (ctrl - act) / tau."""
    plant = _rig(tail_lag=lag)
    d = _forward(plant, act=1.0, ctrl=4.0)
    assert d.act_dot[0] == pytest.approx((4.0 - 1.0) / lag, rel=1e-12)


@pytest.mark.parametrize("gain", [0.5, 1.0, 2.0])
def test_tail_gain_scales_the_force(gain):
    """qfrc_actuator = L k act."""
    plant = _rig(tail_gain=gain)
    d = _forward(plant, act=3.0)
    assert d.qfrc_actuator[plant.dof] == pytest.approx(ARM_LENGTH * gain * 3.0, rel=1e-9)


def _plant_config(variant: str):
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return compose("config", overrides=[f"plant={variant}"]).plant


def test_the_three_variants_differ_by_at_least_two_in_inertia_lag_and_damping():
    cfgs = {v: _plant_config(v) for v in VARIANTS}
    light, nominal, heavy = (cfgs[v] for v in VARIANTS)
    for key in ("yaw_inertia", "tail_lag", "yaw_damping"):
        assert light[key] < nominal[key] < heavy[key]
        assert heavy[key] / light[key] >= 2.0, key
    # ... and the compiled models really carry them.
    for v, c in cfgs.items():
        plant = MujocoPlant(
            RIG,
            actuator=c.actuator,
            sensor=c.sensor,
            relative_degree=3,
            parameters={
                k: c[k]
                for k in ("yaw_inertia", "yaw_damping", "bearing_friction", "tail_lag", "tail_gain")
            },
        )
        m = plant.model
        assert m.dof_M0[plant.dof] == pytest.approx(c.yaw_inertia), v
        assert m.dof_damping[plant.dof] == pytest.approx(c.yaw_damping), v
        assert m.actuator_dynprm[plant.actuator_id, 0] == pytest.approx(c.tail_lag), v


@pytest.mark.parametrize(
    ("parameters", "match"),
    [
        ({"rotor_speed": 1.0}, r"unknown parameter.*rotor_speed"),
        ({"yaw_inertia": -0.2}, r"plant\.yaw_inertia"),
        ({"yaw_inertia": 0.0}, r"plant\.yaw_inertia"),
        ({"yaw_damping": -1.0}, r"plant\.yaw_damping"),
        ({"bearing_friction": -0.01}, r"plant\.bearing_friction"),
        ({"tail_lag": -0.1}, r"plant\.tail_lag"),
        ({"tail_gain": float("nan")}, r"plant\.tail_gain"),
    ],
)
def test_bad_parameter_is_named(parameters, match):
    with pytest.raises(ValueError, match=match):
        _rig(**parameters)


def test_tail_lag_on_an_actuator_without_a_filter_is_named():
    with pytest.raises(ValueError, match=r"plant\.tail_lag.*shoulder_torque.*filter"):
        MujocoPlant(
            ARM, actuator="shoulder_torque", sensor="shoulder_angle", parameters={"tail_lag": 0.1}
        )


def _joint_inertia(plant) -> float:
    """Inertia about the actuated joint: unit torque, no gravity, at rest."""
    m, d = plant.model, plant.data
    d.qvel[:] = 0.0
    d.ctrl[:] = 0.0
    d.qfrc_applied[plant.dof] = 1.0
    gravity = m.opt.gravity.copy()
    m.opt.gravity[:] = 0.0
    mujoco.mj_forward(m, d)
    m.opt.gravity[:] = gravity
    return 1.0 / d.qacc[plant.dof]


GEOM_ONLY = """
<mujoco><option timestep="0.001"/>
<worldbody><body name="paddle"><joint name="hinge" axis="0 0 1"/>
  <geom type="box" size="0.3 0.05 0.02" pos="0.3 0 0" density="800"/>
</body></worldbody>
<actuator><motor name="drive" joint="hinge" ctrlrange="-1 1"/></actuator>
<sensor><jointpos name="angle" joint="hinge"/></sensor></mujoco>
"""


@pytest.mark.parametrize("value", [0.5, 1.0, 2.0])
def test_yaw_inertia_is_about_the_joint_axis_when_the_centre_of_mass_is_off_it(value):
    """The arm's centre of mass is 0.5 m from its hinge (parallel-axis theorem)."""
    plant = MujocoPlant(
        ROOT / "models/single_link_arm/single_link_arm.xml",
        actuator="shoulder_torque",
        sensor="shoulder_angle",
        parameters={"yaw_inertia": value},
    )
    assert _joint_inertia(plant) == pytest.approx(value, rel=1e-9)


def test_yaw_inertia_on_a_body_whose_inertia_comes_from_its_geoms(tmp_path):
    path = tmp_path / "paddle.xml"
    path.write_text(GEOM_ONLY)
    before = _joint_inertia(MujocoPlant(path, actuator="drive", sensor="angle"))
    plant = MujocoPlant(
        path, actuator="drive", sensor="angle", parameters={"yaw_inertia": 3 * before}
    )
    assert _joint_inertia(plant) == pytest.approx(3 * before, rel=1e-9)
    with pytest.raises(ValueError, match=r"plant.yaw_inertia must exceed m r\^2"):
        MujocoPlant(
            path, actuator="drive", sensor="angle", parameters={"yaw_inertia": 0.5 * before}
        )


def test_rk4_is_rejected_with_a_reason(tmp_path):
    path = tmp_path / "rk4.xml"
    path.write_text(
        GEOM_ONLY.replace(
            '<option timestep="0.001"/>', '<option timestep="0.001" integrator="RK4"/>'
        )
    )
    with pytest.raises(ValueError, match="RK4 integrator is not supported"):
        MujocoPlant(path, actuator="drive", sensor="angle")


def test_a_silent_mujoco_reset_of_the_velocity_is_reported(tmp_path):
    """A huge torque makes the velocity non-finite; MuJoCo would reset the state."""
    path = tmp_path / "paddle.xml"
    path.write_text(GEOM_ONLY)
    plant = MujocoPlant(path, actuator="drive", sensor="angle")
    plant.actuate(0.0, 1e300)
    with pytest.raises(FloatingPointError, match="unstable simulation"):
        for _ in range(100):
            plant.advance()
