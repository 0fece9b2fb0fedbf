"""Controller kinds by name: ``controller.kind`` -> the class and its config schema.

Every controller class carries ``kind`` (its name here), ``Config`` (its schema, a
:class:`~rhonn_mj.control.base.ControllerConfig` dataclass whose defaults are the tuned
values) and ``needs_truth``. Only a controller with ``needs_truth = True`` (the oracle,
:mod:`rhonn_mj.control.oracle`) is handed the plant's truth channel; every other
controller is built from its config, the relative degree, the control period and the
input limits, and sees ``(t, y, reference)`` only.
"""

from __future__ import annotations

from dataclasses import is_dataclass
from typing import Any

from rhonn_mj.control.adrc import ADRCController
from rhonn_mj.control.hgo_fl import HGOFLController
from rhonn_mj.control.oracle.computed_torque import ComputedTorqueController
from rhonn_mj.control.pid import PIDController
from rhonn_mj.control.rhonn.controller import RHONNController

__all__ = ["CONTROLLERS", "controller_class", "controller_config", "make_controller"]

#: kind -> controller class, in the order tables list them (the oracle last).
CONTROLLERS = {
    cls.kind: cls
    for cls in (
        RHONNController,
        PIDController,
        ADRCController,
        HGOFLController,
        ComputedTorqueController,
    )
}


def controller_class(kind: str) -> type:
    """The controller class of ``kind``; ValueError listing the known kinds otherwise."""
    try:
        return CONTROLLERS[kind]
    except (KeyError, TypeError):
        raise ValueError(
            f"controller.kind: unknown controller {kind!r}; known: {', '.join(CONTROLLERS)}"
        ) from None


def controller_config(config: Any):
    """The typed config of a controller: its schema's dataclass, validated.

    ``config`` is a schema instance, or a mapping with ``kind`` (merged into that kind's
    schema, so an unknown key or a wrong type is an error naming it).
    """
    if is_dataclass(config):
        cls = controller_class(getattr(config, "kind", None))
        if not isinstance(config, cls.Config):
            raise ValueError(
                f"controller.kind is {config.kind!r} but the controller settings are those of "
                f"{type(config).__name__}; pick the preset with controller=<preset> (the "
                f"presets of kind {config.kind!r} start from its schema)"
            )
        return config
    from omegaconf import OmegaConf  # only for plain mappings (tests, scripts)

    cls = controller_class(dict(config).get("kind", "rhonn"))
    return OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(cls.Config), config))


def make_controller(
    config: Any,
    *,
    relative_degree: int,
    dt: float,
    u_limits: tuple[float, float],
    nsim: int = 1,
    truth=None,
):
    """Build the controller of ``config.kind``.

    ``truth`` is a callable that returns the plant's truth channel
    (:class:`~rhonn_mj.sim.protocols.TruthChannel`); it is called, and its channel
    handed over, for an oracle (``needs_truth``) only.

    Raises ValueError naming the setting for any bad value, before the first step.
    """
    config = controller_config(config)
    cls = CONTROLLERS[config.kind]
    kwargs = dict(relative_degree=relative_degree, dt=dt, u_limits=u_limits, nsim=nsim)
    if cls.needs_truth:
        if truth is None:
            raise ValueError(f"controller.kind={config.kind!r} needs the plant's truth channel")
        kwargs["truth"] = truth()
    return cls(config, **kwargs)
