"""The typed configuration schema, registered in Hydra's ConfigStore.

The dataclasses here (and the per-concern ones they nest, defined beside the code they
configure) are Hydra structured configs: a value of the wrong type or a key that does
not exist is rejected by Hydra when the config is composed, before anything is built.
Range checks that need more than a type (Hurwitz gains, names in the MJCF, the control
period against the timestep) happen in the builders, also before the simulation starts.

``conf/config.yaml`` starts its defaults list with ``rhonn_mj_schema``, the node stored
here, and fills it from the config groups (plant, controller, reference, disturbance,
sensor, recording, experiment).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from rhonn_mj.control.rhonn.controller import RHONNControllerConfig
from rhonn_mj.plant.sensors import SensorConfig
from rhonn_mj.signals.disturbances import DisturbanceConfig
from rhonn_mj.signals.references import ReferenceConfig
from rhonn_mj.sim.metrics import POOR_ERROR_FRACTION, POOR_SATURATION

__all__ = [
    "PlantConfig",
    "SimConfig",
    "MetricsConfig",
    "RecordingConfig",
    "FleetConfig",
    "Config",
    "register_configs",
]


@dataclass
class PlantConfig:
    """The MuJoCo plant: an MJCF file, the actuator driven and the scalar sensor read.

    A relative ``mjcf`` path is looked up from the working directory, then from the
    project root (so the shipped models work from anywhere). ``sensor`` must be a
    ``jointpos`` sensor of the joint the actuator moves, or ``auto`` (that sensor, added
    if the model has none); ``timestep`` [s] and ``integrator`` (euler, implicit,
    implicitfast), when set, replace the model's ``<option>`` (docs/own_plant.md).
    """

    name: str = "???"
    mjcf: str = "???"  # mandatory: every plant preset (or the user) names the model,
    actuator: str = "???"  # the actuator driven and the sensor read
    sensor: str = "???"
    relative_degree: int = 2
    timestep: float | None = None
    integrator: str | None = None
    # Physical parameters, applied through MjSpec (rhonn_mj.plant.mujoco_plant.PARAMETERS);
    # null keeps the model's value.
    yaw_inertia: float | None = None
    yaw_damping: float | None = None
    bearing_friction: float | None = None
    tail_lag: float | None = None
    tail_gain: float | None = None

    def options(self) -> dict[str, float | str | None]:
        """The model options ``timestep`` and ``integrator``, as
        :class:`rhonn_mj.plant.mujoco_plant.MujocoPlant` takes them."""
        return {"timestep": self.timestep, "integrator": self.integrator}

    def parameters(self) -> dict[str, float | None]:
        """The physical parameters by name, as
        :class:`rhonn_mj.plant.mujoco_plant.MujocoPlant` takes them."""
        names = ("yaw_inertia", "yaw_damping", "bearing_friction", "tail_lag", "tail_gain")
        return {name: getattr(self, name) for name in names}


@dataclass
class SimConfig:
    """Horizon and control period [s]; the period must be a multiple of the timestep."""

    duration: float = 20.0
    control_period: float = 1.0e-3


@dataclass
class MetricsConfig:
    """Errors are measured over ``t >= t_start`` [s]. A run whose true tracking error
    ``|y_d - x1|`` exceeds ``divergence_bound`` (in the output's unit: 10 rad is more
    than a turn and a half off on the shipped hinges) is ``diverged`` at that time,
    not only one whose numbers go non-finite.

    A run that ends ``ok`` but plainly did not track is marked ``tracking: poor``
    (:mod:`rhonn_mj.sim.metrics`): its RMS tracking error is at least
    ``poor_error_fraction`` times the reference's RMS deviation from its mean (both over
    ``t >= t_start``), or its input was saturated more than ``poor_saturation`` (a
    fraction, 0..1) of the run."""

    t_start: float = 5.0
    divergence_bound: float = 10.0
    poor_error_fraction: float = POOR_ERROR_FRACTION
    poor_saturation: float = POOR_SATURATION

    def verdict(self) -> dict[str, float]:
        """The verdict's thresholds, as :func:`rhonn_mj.sim.metrics.compute_metrics`
        takes them."""
        return {
            "poor_error_fraction": self.poor_error_fraction,
            "poor_saturation": self.poor_saturation,
        }


@dataclass
class RecordingConfig:
    """Rerun recording: ``mode`` is file (``run.rrd`` in the run dir), spawn, connect or off.

    ``address`` is the viewer's gRPC address for connect; chunks are sent every ``chunk_s``
    simulated seconds and at most ``max_rate_hz`` times per wall-clock second; the 3D
    scene is captured at ``scene_fps`` frames per simulated second.
    """

    mode: str = "file"
    path: str = "run.rrd"
    address: str | None = None
    chunk_s: float = 0.1
    max_rate_hz: float | None = 30.0
    scene_fps: float = 50.0


@dataclass
class FleetConfig:
    """``experiments/fleet.py``: ``nsim`` plants whose parameters named in ``vary`` (plant
    parameter names, e.g. ``yaw_inertia``) are multiplied by log-uniform factors in
    ``[1/spread, spread]`` (seeded by ``seed``); ``nthread`` threads run the plants
    (0: all CPUs). Plant ``i`` seeds its sensor noise with the run's ``seed + i``.

    ``m_e`` is the error bound M_e that ``fleet.json`` counts the plants out of (max
    tracking error after ``metrics.t_start``), in the output's unit, for a controller
    without a supervisor (one with an enabled supervisor uses its own
    ``controller.supervisor.m_e``); null: not counted.

    ``shard``, ``num_shards``: run only shard ``shard`` (0-based) of the fleet split into
    ``num_shards`` contiguous slices, as one of several jobs (every job samples the same
    ``nsim`` parameters); ``experiments/fleet.py --gather DIR...`` joins their outputs
    into the ``fleet.json`` one job would write.
    """

    nsim: int = 16
    vary: list[str] = field(default_factory=list)
    spread: float = 2.0
    nthread: int = 0
    seed: int = 0
    m_e: float | None = None
    shard: int = 0
    num_shards: int = 1


@dataclass
class Config:
    """One run of the suite."""

    plant: PlantConfig = field(default_factory=PlantConfig)
    sensor: SensorConfig = field(default_factory=SensorConfig)
    # One schema per controller kind (rhonn_mj.control.registry); the group's presets
    # start from theirs, so the node takes that kind's type when composed.
    controller: Any = field(default_factory=RHONNControllerConfig)
    reference: ReferenceConfig = field(default_factory=ReferenceConfig)
    disturbance: DisturbanceConfig = field(default_factory=DisturbanceConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    metrics: MetricsConfig = field(default_factory=MetricsConfig)
    recording: RecordingConfig = field(default_factory=RecordingConfig)
    fleet: FleetConfig = field(default_factory=FleetConfig)
    seed: int = 0
    name: str = "run"
    overwrite: bool = False  # replace a run already in the output directory


def register_configs() -> None:
    """Store the schema as ``rhonn_mj_schema`` and each controller kind's schema as
    ``controller/<kind>_schema``, which the presets in ``conf/controller/`` (and a user's
    presets of a plug-in kind, in their own config directory) extend (idempotent).

    The controller plug-ins (:mod:`rhonn_mj.control.registry`) are loaded here, for
    their schemas. One that fails to load gets a schema that takes any key
    (``{kind: <kind>}``), so that its presets still compose and the run stops at the
    build with the plug-in's one-line error (exit status 2), not at Hydra's "could not
    find ``<kind>_schema``".
    """
    from hydra.core.config_store import ConfigStore  # hydra only where configs are composed

    from rhonn_mj.control.registry import CONTROLLERS, load_plugins
    from rhonn_mj.runners.compare import CompareConfig

    store = ConfigStore.instance()
    store.store(name="compare_schema", node=CompareConfig)
    schema = Config()
    schema.controller = None  # typed by the controller preset, whichever kind it is
    store.store(name="rhonn_mj_schema", node=schema)
    for kind, cls in CONTROLLERS.items():
        store.store(group="controller", name=f"{kind}_schema", node=cls.Config)
    classes, errors = load_plugins()
    for kind, cls in classes.items():
        store.store(group="controller", name=f"{kind}_schema", node=cls.Config)
    for kind in errors.keys() - classes.keys() - CONTROLLERS.keys() - {""}:
        store.store(group="controller", name=f"{kind}_schema", node={"kind": kind})
