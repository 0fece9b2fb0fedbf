"""The suite's experiments as Gymnasium environments (docs/gymnasium.md).

Importing this module registers the ids (Gymnasium 1.x has no entry-point group for
environments; ``gymnasium.make("rhonn_mj.envs:<id>")`` imports it first)::

    import gymnasium

    env = gymnasium.make("rhonn_mj.envs:ArmTracking-v0")       # experiment=paper_sim1
    env = gymnasium.make("rhonn_mj.envs:HeliYawTracking-v0")   # experiment=heli_course
    env = gymnasium.make("rhonn_mj.envs:Tracking-v0", overrides=["experiment=heli_sine"])

Every id takes the keyword arguments of :class:`TrackingEnv` (``overrides`` are added
to the id's experiment). :func:`make_env` builds the environment of a config or of
overrides directly; :class:`ControllerPolicy` drives one with a suite controller.

Needs the ``gym`` extra (``pip install "rhonn_mj[gym]"``).
"""

from __future__ import annotations

try:
    from gymnasium.envs.registration import register, registry
except ImportError as exc:  # the optional extra is not installed
    raise ImportError(
        'rhonn_mj.envs needs Gymnasium: pip install "rhonn_mj[gym]" (gymnasium>=1.0,<2)'
    ) from exc

from rhonn_mj.envs.tracking import ControllerPolicy, TrackingEnv, make_env

__all__ = ["TrackingEnv", "ControllerPolicy", "make_env", "IDS"]

#: id -> the experiment preset it runs (None: the config's default, ``paper_sim2``)
IDS = {
    "ArmTracking-v0": "paper_sim1",
    "HeliYawTracking-v0": "heli_course",
    "Tracking-v0": None,
}

for _id, _experiment in IDS.items():
    if _id not in registry:
        register(
            id=_id,
            entry_point="rhonn_mj.envs.tracking:TrackingEnv",
            kwargs={"experiment": _experiment} if _experiment else {},
            nondeterministic=False,
        )
