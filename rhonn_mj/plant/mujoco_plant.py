"""A SISO MuJoCo plant: one actuator in, one sensor out, a disturbance torque on the joint.

:class:`MujocoPlant` owns the ``MjModel``/``MjData`` and is the only place (with the
fleet runner) where the suite imports mujoco. Its control-side surface is small:

- :meth:`measure` returns the sensed output y at the current time, a copy of one
  scalar sensor reading through the sensor model;
- :meth:`actuate` sets the control and the disturbance torque ``d`` on the actuated
  joint (``qfrc_applied``);
- :meth:`advance` steps the physics ``n_substeps`` times (one control period).

Sampling: :meth:`advance` ends with ``mj_step1`` (positions, velocities and the sensors
of the new state) and starts with the matching ``mj_step2`` (forces from the control
just set, acceleration, integration), MuJoCo's documented split for a controller that
reads sensors and then sets controls. So a position or velocity sensor read at ``t_k``
gives the output at ``t_k``, not at the start of the previous physics step as after a
plain ``mj_step`` (sensors of MuJoCo's acceleration stage, such as force or
accelerometer sensors, are still those of the last physics step). RK4 is rejected:
MuJoCo runs the split step as Euler for it (``plant.integrator`` replaces the model's).
A physics step that goes unstable (MuJoCo's bad-acceleration warning, after which it
silently resets the state) raises ``FloatingPointError``.

The true state is reachable only through the explicitly named truth channel
(:meth:`true_state`, :meth:`true_dynamics`), which the loop hands to the metrics and
the recorder, never to the controller.

The true normal-form state of the actuated joint is ``x = [q, q', q'', ...][:rho]``.
The sensor must measure that joint's position (a ``jointpos`` sensor of the joint the
actuator moves), so that the controller's output and the truth the metrics score are the
same quantity; ``sensor="auto"`` takes that sensor, adding it when the model has none.
Its unit is the joint's: rad for a hinge, m for a slide (:attr:`MujocoPlant.unit`).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from rhonn_mj.plant.sensors import SensorConfig, SensorModel

__all__ = ["MujocoPlant", "PARAMETERS", "AUTO_SENSOR", "INTEGRATORS"]

#: Physical parameters settable by name, each applied to the MjSpec before compiling
#: (editing compiled MjModel fields does not reliably change the dynamics). They act on
#: the actuated joint, its body and the actuator, so they apply to any SISO model:
PARAMETERS = {
    "yaw_inertia": "moment of inertia of the actuated joint's body about the joint axis "
    "[kg m^2] (the axis must be a principal axis of that body's inertia)",
    "yaw_damping": "viscous damping of the actuated joint [N m s/rad]",
    "bearing_friction": "dry friction (frictionloss) of the actuated joint [N m]",
    "tail_lag": "time constant of the actuator's first-order lag [s] (dyntype filter)",
    "tail_gain": "actuator gain, force or torque per unit command (gainprm[0])",
}


#: ``plant.sensor`` value that takes the jointpos sensor of the actuated joint, adding one
#: (named ``<joint>_pos``) when the model has none.
AUTO_SENSOR = "auto"

#: ``plant.integrator`` values, MuJoCo's names; RK4 is not among them (see the module doc).
INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}

#: The unit of a jointpos reading, by joint type (the only joints one dof can belong to
#: alone).
_UNITS = {int(mujoco.mjtJoint.mjJNT_HINGE): "rad", int(mujoco.mjtJoint.mjJNT_SLIDE): "m"}


def _names(model: mujoco.MjModel, objtype: mujoco.mjtObj, count: int) -> list[str]:
    return [mujoco.mj_id2name(model, objtype, i) or f"<unnamed {i}>" for i in range(count)]


def _actuator_id(model: mujoco.MjModel, name: str) -> int:
    """The actuator's id; ValueError naming ``plant.actuator`` and the actuators there are."""
    a = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
    if a < 0:
        names = _names(model, mujoco.mjtObj.mjOBJ_ACTUATOR, model.nu)
        raise ValueError(f"plant.actuator: no actuator named {name!r} in the model; it has {names}")
    return a


def _actuated_dof(model: mujoco.MjModel, data: mujoco.MjData, a: int, name: str) -> int:
    """The single degree of freedom actuator ``a`` moves, from its moment arm.

    The moment arm covers every transmission (joint, tendon, site, slider-crank, body):
    whichever it is, it must move exactly one dof.
    """
    mujoco.mj_forward(model, data)
    adr, nnz = data.moment_rowadr[a], data.moment_rownnz[a]
    cols = data.moment_colind[adr : adr + nnz]
    cols = [
        int(c) for c, v in zip(cols, data.actuator_moment[adr : adr + nnz], strict=True) if v != 0.0
    ]
    if len(cols) != 1:
        raise ValueError(
            f"plant.actuator: {name!r} moves {len(cols)} degrees of freedom "
            f"(dofs {cols}); a SISO plant needs an actuator on exactly one joint dof"
        )
    return cols[0]


def _jointpos_sensors(model: mujoco.MjModel, joint: int) -> list[int]:
    """The ids of the jointpos sensors of ``joint``."""
    return [
        s
        for s in range(model.nsensor)
        if model.sensor_type[s] == mujoco.mjtSensor.mjSENS_JOINTPOS
        and model.sensor_objtype[s] == mujoco.mjtObj.mjOBJ_JOINT
        and model.sensor_objid[s] == joint
    ]


def _sensor_kind(model: mujoco.MjModel, s: int) -> str:
    """A sensor's type as MJCF spells it (``jointpos``, ``actuatorfrc``, ...)."""
    return mujoco.mjtSensor(int(model.sensor_type[s])).name.removeprefix("mjSENS_").lower()


class MujocoPlant:
    """A MuJoCo model seen through one actuator and one scalar sensor.

    Parameters
    ----------
    mjcf : path to the MJCF file.
    actuator : name of the actuator the controller drives (``plant.actuator``).
    sensor : name of the sensor the controller reads (``plant.sensor``): a ``jointpos``
        sensor of the joint the actuator moves, or :data:`AUTO_SENSOR` (``"auto"``) for
        that joint's jointpos sensor, added to the model if it has none.
    relative_degree : rho, the length of the true normal-form state (1..3).
    control_period : control period [s]; must be an integer multiple of the model's
        ``<option timestep>``.
    parameters : physical parameters by name (see :data:`PARAMETERS`); ``None`` values
        keep the model's own.
    sensor_model : delay, noise and quantization of the sensed output (default ideal).
    seed : seeds the sensor noise.
    timestep : replaces the model's ``<option timestep>`` [s] (``plant.timestep``);
        None keeps it.
    integrator : replaces the model's ``<option integrator>`` (``plant.integrator``, one
        of :data:`INTEGRATORS`); None keeps it.

    Attributes
    ----------
    unit : the unit of the output (and of the tracking error): ``"rad"`` for a hinge,
        ``"m"`` for a slide.
    sensor_added : True if the jointpos sensor was added by ``sensor="auto"``.

    Raises
    ------
    ValueError
        If the file does not exist or does not compile, a name is not in the model
        (the message lists the names that are), the actuator moves more or fewer than
        one degree of freedom, the sensor is not a jointpos sensor of the joint it
        moves, the integrator is RK4, or the control period is not a multiple of the
        timestep.
    """

    def __init__(
        self,
        mjcf: str | Path,
        *,
        actuator: str,
        sensor: str,
        relative_degree: int = 2,
        control_period: float = 1e-3,
        parameters: dict[str, float | None] | None = None,
        sensor_model: SensorConfig | None = None,
        seed: int = 0,
        timestep: float | None = None,
        integrator: str | None = None,
    ) -> None:
        path = Path(mjcf)
        if not path.is_file():
            raise ValueError(f"plant.mjcf: no such file {str(path)!r}")
        try:
            self.spec = mujoco.MjSpec.from_file(str(path))
        except Exception as exc:  # mujoco raises ValueError with the parser's message
            raise ValueError(f"plant.mjcf: {path} does not compile: {exc}") from exc
        self._set_options(timestep, integrator)
        try:
            self.model = self.spec.compile()
        except Exception as exc:
            raise ValueError(f"plant.mjcf: {path} does not compile: {exc}") from exc
        self.sensor_added = False
        if sensor == AUTO_SENSOR:
            sensor = self._auto_sensor(actuator)
        self._setup(actuator, sensor, relative_degree, control_period)
        sensor_model = sensor_model or SensorConfig()
        params = {k: v for k, v in (parameters or {}).items() if v is not None}
        native_delay = sensor_model.delay if sensor_model.delay_mode == "mujoco" else 0.0
        if params or native_delay:
            self._edit_spec(params, native_delay)
            self.model = self.spec.compile()
            self._setup(actuator, sensor, relative_degree, control_period)
        self.sensor_model = SensorModel(sensor_model, control_period=control_period, seed=seed)
        if self.sensor_model.is_ideal:
            self.measure = self._clean_reading

    def _set_options(self, timestep: float | None, integrator: str | None) -> None:
        """``plant.timestep`` and ``plant.integrator`` into the MjSpec (None keeps the model's)."""
        if timestep is not None:
            if not (isinstance(timestep, int | float) and np.isfinite(timestep) and timestep > 0):
                raise ValueError(
                    f"plant.timestep must be a finite number > 0 [s], got {timestep!r}"
                )
            self.spec.option.timestep = float(timestep)
        if integrator is not None:
            key = str(integrator).lower()
            if key not in INTEGRATORS:
                raise ValueError(
                    f"plant.integrator must be one of {sorted(INTEGRATORS)} or null (the "
                    f"model's), got {integrator!r} (RK4 is not supported: docs/own_plant.md)"
                )
            self.spec.option.integrator = int(INTEGRATORS[key])

    def _auto_sensor(self, actuator: str) -> str:
        """``plant.sensor=auto``: the name of the jointpos sensor of the joint the actuator
        moves; one named ``<joint>_pos`` is added to the spec (and the model recompiled)
        if the model has none."""
        m = self.model
        a = _actuator_id(m, actuator)
        joint = int(m.dof_jntid[_actuated_dof(m, mujoco.MjData(m), a, actuator)])
        found = [s for s in _jointpos_sensors(m, joint) if m.sensor_dim[s] == 1]
        if found:
            return mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_SENSOR, found[0]) or ""
        joint_name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, joint)
        if not joint_name:
            raise ValueError(
                f"plant.sensor=auto: the joint actuator {actuator!r} moves has no name, so no "
                "sensor can be added to it; name the joint in the MJCF"
            )
        names = set(_names(m, mujoco.mjtObj.mjOBJ_SENSOR, m.nsensor))
        name = f"{joint_name}_pos"
        while name in names:
            name += "_"
        self.spec.add_sensor(
            name=name,
            type=mujoco.mjtSensor.mjSENS_JOINTPOS,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=joint_name,
        )
        self.model = self.spec.compile()
        self.sensor_added = True
        return name

    def _edit_spec(self, params: dict[str, float], sensor_delay: float) -> None:
        """Apply named physical parameters and a native sensor delay to the MjSpec."""
        unknown = sorted(set(params) - set(PARAMETERS))
        if unknown:
            raise ValueError(f"plant: unknown parameter(s) {unknown}; known: {sorted(PARAMETERS)}")
        for name, value in params.items():
            positive = name in ("yaw_inertia", "tail_lag")
            if not np.isfinite(value) or value < 0 or (positive and value == 0):
                bound = "> 0" if positive else ">= 0"
                raise ValueError(f"plant.{name} must be a finite number {bound}, got {value!r}")
        m = self.model
        joint = self.spec.joint(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, self.joint))
        act = self.spec.actuator(self.actuator_name)
        if "yaw_inertia" in params:
            self._set_axis_inertia(joint.parent, params["yaw_inertia"])
        if "yaw_damping" in params:
            damping = np.array(joint.damping, dtype=float).ravel()
            damping[0] = params["yaw_damping"]
            joint.damping = damping if damping.size > 1 else damping[0]
        if "bearing_friction" in params:
            joint.frictionloss = params["bearing_friction"]
        if "tail_lag" in params:
            if m.actuator_dyntype[self.actuator_id] != mujoco.mjtDyn.mjDYN_FILTER:
                raise ValueError(
                    f"plant.tail_lag: actuator {self.actuator_name!r} has no first-order lag; "
                    "it needs dyntype='filter'"
                )
            dynprm = np.array(act.dynprm, dtype=float)
            dynprm[0] = params["tail_lag"]
            act.dynprm = dynprm
        if "tail_gain" in params:
            gainprm = np.array(act.gainprm, dtype=float)
            gainprm[0] = params["tail_gain"]
            act.gainprm = gainprm
        if sensor_delay > 0:
            sensor = self.spec.sensor(self.sensor_name)
            # MuJoCo looks the reading up at time t - delay; with t accumulated in floating
            # point that falls one sample short now and then (seen at t = 8.004 s on the arm
            # with a 5 ms delay), so ask for a millionth of a timestep less.
            sensor.delay = sensor_delay - 1e-6 * m.opt.timestep
            sensor.nsample = int(np.ceil(sensor_delay / m.opt.timestep)) + 2

    def _set_axis_inertia(self, body, value: float) -> None:
        """Set the inertia of the actuated joint's body about the joint axis to ``value``.

        From the compiled body (so a body whose inertia MuJoCo computed from its geoms
        works too): with mass m and its centre of mass at distance r from the axis, the
        principal moment about the parallel axis through the centre of mass becomes
        ``value - m r^2`` (parallel-axis theorem); the body's inertia is then written
        explicitly. The axis must be a principal axis of the body's inertia.
        """
        m, j = self.model, self.joint
        b = int(m.jnt_bodyid[j])
        axis = m.jnt_axis[j] / np.linalg.norm(m.jnt_axis[j])
        principal = np.flatnonzero(np.isclose(np.abs(axis), 1.0))
        if (
            m.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE
            or principal.size != 1
            or not np.allclose(m.body_iquat[b], [1, 0, 0, 0])
        ):
            raise ValueError(
                "plant.yaw_inertia: the actuated joint must be a hinge along a principal "
                f"axis of the inertia of body {body.name!r} (axis {list(m.jnt_axis[j])})"
            )
        c = int(principal[0])
        offset = m.body_ipos[b] - m.jnt_pos[j]
        r2 = float(offset @ offset - (offset @ axis) ** 2)
        mass = float(m.body_mass[b])
        about_com = value - mass * r2
        if not about_com > 0:
            raise ValueError(
                f"plant.yaw_inertia must exceed m r^2 = {mass * r2:.6g} kg m^2 (mass {mass:.6g} "
                f"kg at {np.sqrt(r2):.6g} m from the axis), got {value}"
            )
        inertia = m.body_inertia[b].copy()
        inertia[c] = about_com
        lo, hi = sorted((i for i in range(3) if i != c), key=lambda i: inertia[i])
        # Keep the inertia physical (triangle inequalities A + B >= C, |A - B| <= C) by
        # adjusting the two other principal moments; with a single hinge they do not
        # enter the dynamics.
        margin = 1.0 + 1e-6  # MuJoCo's check must not fail on rounding
        if inertia[lo] + inertia[hi] < inertia[c] * margin:
            inertia[[lo, hi]] *= margin * inertia[c] / (inertia[lo] + inertia[hi])
        if inertia[hi] - inertia[lo] > inertia[c]:
            inertia[hi] = inertia[lo] + inertia[c] / margin
        body.explicitinertial = True
        body.mass = mass
        body.ipos = m.body_ipos[b].copy()
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        body.inertia = inertia

    def _setup(self, actuator, sensor, relative_degree, control_period) -> None:
        m = self.model
        self.actuator_id = _actuator_id(m, actuator)
        sensor_id = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, sensor)
        if sensor_id < 0:
            names = _names(m, mujoco.mjtObj.mjOBJ_SENSOR, m.nsensor)
            raise ValueError(
                f"plant.sensor: no sensor named {sensor!r} in the model; it has {names} "
                f"(or {AUTO_SENSOR!r}: the actuated joint's position)"
            )
        if m.sensor_dim[sensor_id] != 1:
            raise ValueError(
                f"plant.sensor: {sensor!r} has dimension {m.sensor_dim[sensor_id]}; a scalar "
                "sensor (dimension 1) is expected"
            )
        if not 1 <= relative_degree <= 3:
            raise ValueError(f"plant.relative_degree must be 1, 2 or 3, got {relative_degree}")
        if m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
            raise ValueError(
                "plant.integrator: the model's RK4 integrator is not supported (the loop "
                "splits each control period's first step into mj_step1/mj_step2 to read the "
                "sensors at the sampling instant, which MuJoCo runs as Euler for RK4); set "
                "plant.integrator=implicitfast (or euler, implicit)"
            )
        n_sub = control_period / m.opt.timestep
        if (
            not control_period > 0
            or abs(n_sub - round(n_sub)) > 1e-9 * max(1.0, n_sub)
            or round(n_sub) < 1
        ):
            raise ValueError(
                f"sim.control_period ({control_period} s) must be a positive integer multiple "
                f"of the model timestep ({m.opt.timestep} s; plant.timestep sets it)"
            )
        self.n_substeps = int(round(n_sub))
        self.control_period = float(control_period)
        self.relative_degree = int(relative_degree)
        self.sensor_adr = int(m.sensor_adr[sensor_id])
        self.actuator_name, self.sensor_name = actuator, sensor

        self.data = mujoco.MjData(m)
        d = self.data
        self._sensordata, self._ctrl, self._qfrc_applied = d.sensordata, d.ctrl, d.qfrc_applied
        self._qpos, self._qvel, self._qacc = d.qpos, d.qvel, d.qacc
        # MuJoCo resets the state silently after these; the loop must stop instead.
        self._instability = [
            d.warning[w]
            for w in (
                mujoco.mjtWarning.mjWARN_BADQACC,
                mujoco.mjtWarning.mjWARN_BADQVEL,
                mujoco.mjtWarning.mjWARN_BADQPOS,
            )
        ]
        self.dof = _actuated_dof(m, d, self.actuator_id, actuator)
        self.joint = int(m.dof_jntid[self.dof])
        self._check_sensor(sensor_id)
        self.unit = _UNITS[int(m.jnt_type[self.joint])]
        self.qpos_adr = int(m.jnt_qposadr[self.joint])
        lo, hi = m.actuator_ctrlrange[self.actuator_id]
        self.ctrl_range = (
            (float(lo), float(hi))
            if m.actuator_ctrllimited[self.actuator_id]
            else (-np.inf, np.inf)
        )
        self.reset()

    def _check_sensor(self, sensor_id: int) -> None:
        """The sensor must be a jointpos sensor of the joint the actuator moves.

        The controller tracks the sensed output; the metrics score the true position of
        the actuated joint (:meth:`true_state`). Any other sensor (another joint's, a
        velocity, a site's position, the actuator's length, which is the joint's times
        the gear) would make the two differ, so it is refused.
        """
        m = self.model
        joint = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, self.joint) or f"#{self.joint}"
        if int(m.jnt_type[self.joint]) not in _UNITS:  # a ball or free joint's single dof
            kind = mujoco.mjtJoint(int(m.jnt_type[self.joint])).name
            raise ValueError(
                f"plant.actuator: {self.actuator_name!r} moves one dof of the {kind} joint "
                f"{joint!r}; the suite supports a hinge or slide joint"
            )
        if sensor_id in _jointpos_sensors(m, self.joint):
            return
        name = self.sensor_name
        where = f"actuator {self.actuator_name!r} moves joint {joint!r}"
        wanted = (
            f"the sensor must be a jointpos sensor of {joint!r} (the position the metrics "
            f'score): add <jointpos joint="{joint}"/> or set plant.sensor={AUTO_SENSOR}'
        )
        kind = _sensor_kind(m, sensor_id)
        if kind == "jointpos":
            objid = int(m.sensor_objid[sensor_id])
            other = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, objid) or f"#{objid}"
            raise ValueError(
                f"plant.sensor: {name!r} measures joint {other!r}, but {where}; {wanted}"
            )
        raise ValueError(f"plant.sensor: {name!r} is a {kind} sensor, but {where}; {wanted}")

    def reset(self) -> None:
        """Reset to the ``home`` keyframe if the model has one, else to qpos0."""
        m, d = self.model, self.data
        key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "home")
        if key >= 0:
            mujoco.mj_resetDataKeyframe(m, d, key)
        else:
            mujoco.mj_resetData(m, d)
        mujoco.mj_forward(m, d)  # sensors of the initial state; advance() starts at mj_step2
        if hasattr(self, "sensor_model"):
            self.sensor_model.reset()

    # -- control side -------------------------------------------------------------------
    def measure(self) -> float:
        """The sensed output y at the current time: the sensor reading through the sensor model."""
        return self.sensor_model(float(self._sensordata[self.sensor_adr]))

    def _clean_reading(self) -> float:
        return float(self._sensordata[self.sensor_adr])

    def actuate(self, u: float, d: float = 0.0) -> None:
        """Set the control ``u`` and the disturbance torque ``d`` on the actuated joint."""
        self._ctrl[self.actuator_id] = u
        self._qfrc_applied[self.dof] = d

    def advance(self) -> None:
        """Step the physics over one control period (``n_substeps`` steps).

        Raises FloatingPointError if MuJoCo flagged an unstable state (bad position,
        velocity or acceleration), after which it resets the state silently.
        """
        m, d = self.model, self.data
        t0 = d.time
        mujoco.mj_step2(m, d)  # the rest of the step begun by the last mj_step1
        if self.n_substeps > 1:
            mujoco.mj_step(m, d, self.n_substeps - 1)
        mujoco.mj_step1(m, d)  # positions, velocities and sensors at the new time
        for warning in self._instability:
            if warning.number:
                raise FloatingPointError(
                    "MuJoCo: unstable simulation (non-finite or huge position, velocity or "
                    f"acceleration; MuJoCo reset the state) after t = {t0:.6g} s"
                )

    # -- truth channel (metrics and recording only) -------------------------------------
    def true_state(self, out: np.ndarray | None = None) -> np.ndarray:
        """Truth: ``[q, q', q''][:rho]`` of the actuated joint.

        q'' is the acceleration of the last physics step (one timestep, 1 ms, old: the
        acceleration of the current state needs the control that is not chosen yet).
        """
        x = np.empty(self.relative_degree) if out is None else out
        x[0] = self._qpos[self.qpos_adr]
        if self.relative_degree > 1:
            x[1] = self._qvel[self.dof]
        if self.relative_degree > 2:
            x[2] = self._qacc[self.dof]
        return x

    def truth_channel(self, disturbance: np.ndarray):
        """Truth: a :class:`~rhonn_mj.plant.truth.MujocoTruth` for the oracle (only)."""
        from rhonn_mj.plant.truth import MujocoTruth

        return MujocoTruth(self, disturbance)

    def true_dynamics(self, x_true: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Truth: the plant's f and g of ``x_2' = f + g u`` at recorded states (rho = 2).

        Evaluated after the run on a separate ``MjData`` (the simulation is untouched):
        ``f = q''(u = 0, d = 0)`` and ``g = q''(u = 1) - f``. Other joints are held at
        the reset pose. For an actuator with its own dynamics (a lag), u is its
        activation, the "lag ignored" reading of relative degree 2. For rho != 2 the
        normal form's f and g are not a single acceleration; both are NaN.
        """
        n = x_true.shape[0]
        if self.relative_degree != 2:
            return np.full(n, np.nan), np.full(n, np.nan)
        m = self.model
        probe = mujoco.MjData(m)
        mujoco.mj_resetData(m, probe)
        act_adr = int(m.actuator_actadr[self.actuator_id])
        inputs = probe.act if act_adr >= 0 else probe.ctrl
        index = act_adr if act_adr >= 0 else self.actuator_id
        f = np.empty(n)
        g = np.empty(n)
        for k in range(n):
            probe.qpos[self.qpos_adr] = x_true[k, 0]
            probe.qvel[self.dof] = x_true[k, 1]
            inputs[index] = 0.0
            mujoco.mj_forward(m, probe)
            f[k] = probe.qacc[self.dof]
            inputs[index] = 1.0
            mujoco.mj_forward(m, probe)
            g[k] = probe.qacc[self.dof] - f[k]
        return f, g
