"""A suite experiment as a Gymnasium environment: track the reference with the plant's input.

:class:`TrackingEnv` is one experiment of the suite (its plant, sensor, reference and
disturbance, built by :func:`rhonn_mj.runners.experiment.build` from the same config
``experiments/run.py`` runs) stepped through the same plant surface as the Python
reference loop (:func:`rhonn_mj.sim.loop.simulate`). Each control period ``k``::

    obs_k = [t_k, y_k, y_d(t_k), y_d'(t_k), ..., y_d^(rho)(t_k)]   # y_k = plant.measure()
    u_k = policy(obs_k)                                             # the action
    plant.actuate(u_k, d(t_k)); plant.advance()                     # held over the period
    reward_k = -(y_d(t_k+1) - y_k+1)^2 * dt                          # on the sensed output

so the observation is what a suite controller's ``step(t, y, reference)`` is given, and
:class:`ControllerPolicy` turns such a controller into a policy that reproduces the
suite's own run of the experiment (tests/test_envs.py: equal to 1e-12). The truth (the
true normal-form state, the true tracking error and, with ``true_dynamics=True``, the
true f and g of the plant's truth channel) is in ``info`` only.

An episode ends like the loop's run: ``terminated`` when the run diverges (the sensed
output non-finite, the true tracking error ``|y_d - x1|`` above
``metrics.divergence_bound``, or MuJoCo unstable), ``truncated`` after ``sim.duration``
(``N = sim.duration / sim.control_period`` steps). ``reset(seed=s)`` seeds the sensor
noise and the disturbance's turbulence as the suite's ``seed=s`` does; docs/gymnasium.md
is the user's page.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

__all__ = ["TrackingEnv", "ControllerPolicy", "make_env"]

_NUMBER = (float, int, np.floating, np.integer)


class TrackingEnv(gymnasium.Env):
    """One suite experiment as a Gymnasium environment (module docstring).

    Parameters
    ----------
    config : the run's config: a :class:`~rhonn_mj.config.Config` (from
        :func:`rhonn_mj.compose`), a composed ``DictConfig``, or None to compose one from
        ``experiment`` and ``overrides``.
    experiment : an experiment preset (``conf/experiment/``), e.g. ``paper_sim1``.
    overrides : more Hydra overrides, e.g. ``["sensor=encoder", "sim.duration=2"]``.
    config_dir : a directory of the user's own configs (:func:`rhonn_mj.compose`).
    true_dynamics : also put the plant's true f and g (``x_rho' = f + g u``, from its
        truth channel, :class:`~rhonn_mj.plant.truth.MujocoTruth`) in ``info`` at every
        step (``f_true``, ``g_true``). Off by default: it costs several forward-dynamics
        evaluations per step (docs/gymnasium.md). ValueError if the plant's truth
        channel cannot give them (it says why).
    render_mode : only None (record a run with the suite instead).

    Attributes
    ----------
    observation_space : Box (rho + 3,) float64, ``[t, y, y_d, y_d', ..., y_d^(rho)]``
    action_space : Box (1,) float64, the actuator's ``ctrlrange`` (unbounded if the
        actuator is not ctrllimited); actions outside are clipped to it.
    setup : the built :class:`~rhonn_mj.runners.experiment.Setup` (plant, controller,
        reference and disturbance); its plant's sensor model and its disturbance table
        are those of the current episode's seed.
    config : the typed config.

    Raises
    ------
    SettingError
        (a ``ValueError``) naming a bad setting, before any step.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        config: Any = None,
        *,
        experiment: str | None = None,
        overrides: Sequence[str] = (),
        config_dir: str | Path | None = None,
        true_dynamics: bool = False,
        render_mode: str | None = None,
    ) -> None:
        from rhonn_mj.api import build, compose
        from rhonn_mj.plant.sensors import SensorModel
        from rhonn_mj.runners.exit_status import SettingError
        from rhonn_mj.signals.references import make_reference

        if render_mode is not None:
            raise SettingError(
                f"render_mode: {render_mode!r} is not supported (only None); record a run "
                "with the suite (recording=file) to watch it"
            )
        if isinstance(overrides, str):
            overrides = [overrides]
        if config is None:
            preset = [f"experiment={experiment}"] if experiment else []
            config = compose([*preset, *overrides], config_dir=config_dir)
        elif experiment or overrides or config_dir is not None:
            raise SettingError(
                "TrackingEnv: pass a config, or experiment / overrides / config_dir, not both"
            )
        setup = build(config)
        self.setup = setup
        self.config = c = setup.config
        plant = setup.plant
        self._plant = plant
        self._measure, self._actuate, self._advance = plant.measure, plant.actuate, plant.advance
        self._true_state = plant.true_state
        self.dt = dt = float(c.sim.control_period)
        self.rho = rho = int(c.plant.relative_degree)
        self.steps = n = int(setup.reference.shape[0])
        # the loop's table, and one more row: the reference at t_N for the last observation
        last = make_reference(c.reference)(np.array([n * dt]), rho)
        self._reference = np.concatenate([setup.reference, last])
        self._times = np.arange(n + 1) * dt  # as the loop's times
        # the observations but for y: [t_k, nan, reference[k]], copied row by row
        self._rows = np.column_stack([self._times, np.full(n + 1, np.nan), self._reference])
        self._bound = float(c.metrics.divergence_bound)
        self._sensor_config = plant.sensor_model.config
        self._sensor_model = SensorModel
        # One disturbance table, shared with the setup and the truth channels (the
        # oracle's too): a new seed's table is copied into it.
        self._disturbance = setup.disturbance
        self._disturbance_of = {c.seed: setup.disturbance.copy()}  # a few seeds' tables
        self._seed = c.seed
        self._truth = None
        if true_dynamics:
            try:
                self._truth = plant.truth_channel(setup.disturbance)
            except ValueError as exc:  # this plant's normal form has no f, g there
                message = str(exc).replace("controller.kind=computed_torque", "true_dynamics")
                raise SettingError(message) from exc
        self._k = -1  # no episode yet
        self._done = True
        self._episodes = 0

        lo, hi = (float(v) for v in plant.ctrl_range)
        self.action_space = spaces.Box(low=lo, high=hi, shape=(1,), dtype=np.float64)
        # the range a step passes unchanged: finite, so that an infinite u is caught
        big = np.finfo(np.float64).max
        self._lo, self._hi = max(lo, -big), min(hi, big)
        low = np.full(rho + 3, -np.inf)
        low[0] = 0.0
        self.observation_space = spaces.Box(
            low=low, high=np.full(rho + 3, np.inf), dtype=np.float64
        )
        self.render_mode = None

    # -- seeding -------------------------------------------------------------------------
    def _use_seed(self, seed: int) -> None:
        """The sensor noise and the disturbance of the suite's run with ``seed``."""
        if seed == self._seed:
            return
        plant = self._plant
        plant.sensor_model = self._sensor_model(
            self._sensor_config, control_period=self.dt, seed=seed
        )
        table = self._disturbance_of.get(seed)
        if table is None:
            if len(self._disturbance_of) > 8:  # keep a few tables, not one per episode
                self._disturbance_of.pop(next(iter(self._disturbance_of)))
            t = self._times[:-1]
            table = _disturbance_table(self.config.disturbance, seed, t)
            self._disturbance_of[seed] = table
        np.copyto(self._disturbance, table)
        self._seed = seed

    # -- the Gymnasium surface -------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode at t = 0; ``seed`` seeds it as the suite's ``seed`` setting.

        Without a seed, the first episode has the config's ``seed`` (so the environment
        repeats the suite's run of its config), each later one a seed drawn from the
        environment's generator (Gymnasium's ``np_random``, seeded by the last ``seed``
        given). ``info["seed"]`` is the episode's seed.
        """
        if options:
            raise ValueError(f"reset: options are not used, got {sorted(options)}")
        if seed is None and self._episodes == 0:
            seed = int(self.config.seed)
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
                raise ValueError(f"reset: seed must be an integer >= 0, got {seed!r}")
            seed = int(seed)
        super().reset(seed=seed)
        if seed is None:
            seed = int(self.np_random.integers(2**31))
        self._use_seed(seed)
        self._episodes += 1
        self._plant.reset()  # the keyframe, the sensor model's state (its noise restarts)
        self._k = 0
        self._done = False
        y = self._measure()
        info = self._info(0)
        info["seed"] = seed
        obs = self._rows[0].copy()
        obs[1] = y
        return obs, info

    def step(self, action):
        """Hold ``action`` (the input u, shape (1,)) over one control period.

        Returns ``(obs, reward, terminated, truncated, info)`` (module docstring).
        Raises ValueError for an action of the wrong shape or not finite (the plant
        untouched), RuntimeError before ``reset()`` or after the episode ended.
        """
        if type(action) is np.ndarray and action.shape == (1,):
            u = float(action[0])
        else:
            u = self._control(action)
        if not self._lo <= u <= self._hi:  # outside the range, or NaN
            u = self._clip(u)
        if self._done:
            raise RuntimeError(
                "TrackingEnv.step: the episode has ended (or not started); call reset()"
            )
        k = self._k
        self._actuate(u, self._disturbance[k])
        unstable = False
        try:
            self._advance()
        except FloatingPointError:  # MuJoCo flagged the state unstable (and reset it)
            unstable = True
        k += 1
        self._k = k
        y = self._measure()
        obs = self._rows[k].copy()
        obs[1] = y
        info = self._info(k)
        e = obs[2] - y
        reward = -e * e * self.dt
        diverged = unstable or not math.isfinite(y) or abs(info["tracking_error"]) > self._bound
        truncated = not diverged and k >= self.steps
        if diverged or truncated:
            self._done = True
        info["status"] = "diverged" if diverged else "ok"
        return obs, float(reward), diverged, truncated, info

    def close(self) -> None:
        self._done = True

    # -- helpers -----------------------------------------------------------------------
    @staticmethod
    def _control(action) -> float:
        """``action`` as a float; ValueError naming what is wrong with it."""
        if isinstance(action, _NUMBER) and not isinstance(action, bool):
            return float(action)
        if action is None:
            raise ValueError("action: expected the input u as an array of shape (1,), got None")
        try:
            a = np.asarray(action, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(
                f"action: expected the input u as an array of shape (1,), got {action!r}"
            ) from None
        if a.shape not in ((1,), ()):
            raise ValueError(
                f"action: expected the input u as an array of shape (1,), got shape {a.shape}"
            )
        return float(a.reshape(-1)[0])

    def _clip(self, u: float) -> float:
        """``u`` clipped to the actuator's range; ValueError if it is not finite."""
        if not math.isfinite(u):
            raise ValueError(f"action: the input u must be finite, got {u}")
        return min(max(u, self._lo), self._hi)

    def _info(self, k: int) -> dict:
        """The truth at step ``k`` (never in the observation)."""
        x = self._true_state()
        info = {
            "x_true": x,
            "tracking_error": float(self._reference[k, 0] - x[0]),
            "disturbance": float(self._disturbance[min(k, self.steps - 1)]),
        }
        if self._truth is not None:
            _, f, g = self._truth.normal_form(float(self._times[k]))
            info["f_true"], info["g_true"] = float(f), float(g)
        return info


def _disturbance_table(config, seed: int, t: np.ndarray) -> np.ndarray:
    from rhonn_mj.signals.disturbances import make_disturbance

    return make_disturbance(config, seed=seed)(t)


class ControllerPolicy:
    """A suite controller as a policy for a :class:`TrackingEnv`: observation -> action.

    ``policy(obs)`` is ``controller.step(t, y, reference)`` on ``obs = [t, y, reference]``,
    returned as the action (a new array of shape (1,)). Call :meth:`reset` at the start
    of every episode (it resets the controller's state)::

        env = rhonn_mj.envs.make_env(["experiment=paper_sim1"])
        policy = ControllerPolicy.for_env(env)
        obs, info = env.reset(seed=0)
        policy.reset()
        while True:
            obs, reward, terminated, truncated, info = env.step(policy(obs))
            if terminated or truncated:
                break

    Parameters
    ----------
    controller : a suite controller of one row (``nsim = 1``), e.g. from
        :func:`rhonn_mj.make_controller` or ``env.unwrapped.setup.controller``; it raises
        ``FloatingPointError`` if its state goes non-finite.
    """

    def __init__(self, controller) -> None:
        for name in ("reset", "step"):
            if not callable(getattr(controller, name, None)):
                raise ValueError(
                    f"ControllerPolicy: {type(controller).__name__} is not a controller "
                    f"(it has no {name}())"
                )
        if getattr(controller, "nsim", 1) != 1:
            raise ValueError(
                f"ControllerPolicy: the controller drives {controller.nsim} simulations; "
                "a policy needs one (nsim=1)"
            )
        self.controller = controller
        self._step = controller.step
        rho = getattr(controller, "rho", None)
        self._width = None if rho is None else int(rho) + 3

    @classmethod
    def for_env(cls, env) -> ControllerPolicy:
        """The policy of the controller built with ``env``'s experiment (its config's
        controller; an oracle's truth channel is that environment's plant)."""
        return cls(env.unwrapped.setup.controller)

    def reset(self) -> None:
        """Reset the controller's state (call at every ``env.reset()``)."""
        self.controller.reset()

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        if self._width is not None and observation.shape != (self._width,):
            raise ValueError(
                f"ControllerPolicy: expected an observation of shape ({self._width},) "
                f"[t, y, y_d .. y_d^(rho)], got {np.shape(observation)}"
            )
        u = self._step(observation[0], observation[1], observation[2:])
        return u[:1].copy()


def make_env(config: Any = (), *, config_dir: str | Path | None = None, **kwargs) -> TrackingEnv:
    """A :class:`TrackingEnv` of a config or of overrides (unwrapped; ``gymnasium.make``
    with the registered ids adds Gymnasium's checker and order wrappers).

    ``config``: a :class:`~rhonn_mj.config.Config` / ``DictConfig``, or a list of Hydra
    overrides (``["experiment=heli_course", "sensor=encoder"]``; one string is one
    override). Other keyword arguments go to :class:`TrackingEnv`.
    """
    if isinstance(config, str) or (isinstance(config, Sequence) and not hasattr(config, "keys")):
        overrides = [config] if isinstance(config, str) else list(config)
        return TrackingEnv(overrides=overrides, config_dir=config_dir, **kwargs)
    if config_dir is not None:
        raise ValueError("make_env: config_dir goes with overrides, not with a composed config")
    return TrackingEnv(config, **kwargs)
