"""The Gymnasium environments (rhonn_mj.envs): the checker, the suite's run reproduced by a
suite controller as the policy, seeding, termination, bad actions."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from markdown_blocks import run_page

import rhonn_mj
from rhonn_mj.envs import IDS, ControllerPolicy, TrackingEnv, make_env

SHORT = ["sim.duration=2", "metrics.t_start=0"]
ARM = ["experiment=paper_sim1", *SHORT]
HELI_ENCODER = ["experiment=heli_course", "sensor=encoder", "controller=heli_rhonn", *SHORT]
HELI_NOISY = ["experiment=heli_course", "sensor=cheap", "controller=heli_rhonn_noisy", *SHORT]


def _episode(env, policy, seed):
    """Run one episode with ``policy``: the sensed y, u and the true tracking error per
    step (as the loop records them: before each action), and the last step's flags."""
    obs, info = env.reset(seed=seed)
    policy.reset()
    y, u, e = [], [], []
    while True:
        action = policy(obs)
        y.append(obs[1])
        u.append(action[0])
        e.append(info["tracking_error"])
        obs, reward, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            return np.array(y), np.array(u), np.array(e), terminated, truncated


@pytest.mark.parametrize(
    "overrides, seed, true_dynamics",
    [(ARM, 0, False), (HELI_ENCODER, 0, False), (HELI_NOISY, 5, False), (HELI_NOISY, 5, True)],
    ids=["arm-ideal", "rig-encoder", "rig-noisy-seed5", "rig-noisy-seed5-truth"],
)
def test_a_suite_controller_as_policy_reproduces_the_suites_run(overrides, seed, true_dynamics):
    # composed with seed=0, the episode gets ``seed``; reading the truth changes nothing
    env = make_env(overrides, true_dynamics=true_dynamics)
    policy = ControllerPolicy(rhonn_mj.make_controller([*overrides, f"seed={seed}"]))
    y, u, e, terminated, truncated = _episode(env, policy, seed)
    assert truncated and not terminated and y.size == env.steps == 2000

    setup = rhonn_mj.build([*overrides, f"seed={seed}"])
    for compiled in (False, True):
        run = setup.simulate(compiled=compiled, truth=False)
        assert run.status == "ok" and run.y.size == y.size
        np.testing.assert_allclose(y, run.y, rtol=0, atol=1e-12)
        np.testing.assert_allclose(u, run.u, rtol=0, atol=1e-12)
        np.testing.assert_allclose(e, run.tracking_error, rtol=0, atol=1e-12)
    assert np.ptp(u) > 0.1  # the controller did something


def test_the_oracle_as_policy_sees_the_episodes_truth():
    """for_env's oracle reads the env's plant and the episode seed's disturbance."""
    overrides = [*HELI_NOISY[:2], "controller=heli_computed_torque", *SHORT]
    env = make_env(overrides)
    y, u, e, terminated, truncated = _episode(env, ControllerPolicy.for_env(env), 5)
    run = rhonn_mj.simulate([*overrides, "seed=5"], compiled=False, truth=False)
    assert truncated and run.status == "ok"
    np.testing.assert_allclose(u, run.u, rtol=0, atol=1e-12)
    np.testing.assert_allclose(e, run.tracking_error, rtol=0, atol=1e-12)


def test_reset_seed_reproduces_and_different_seeds_differ():
    env = make_env(HELI_NOISY)
    policy = ControllerPolicy.for_env(env)
    a = _episode(env, policy, 3)
    b = _episode(env, policy, 3)
    c = _episode(env, policy, 4)
    np.testing.assert_array_equal(a[0], b[0])
    assert not np.array_equal(a[0], c[0])  # the sensor noise and the turbulence changed
    _, info = env.reset()
    _, again = env.reset(seed=3)
    assert again["seed"] == 3 and info["seed"] != 3


def test_the_first_unseeded_episode_has_the_configs_seed():
    env = make_env([*HELI_NOISY, "seed=11"])
    assert env.reset()[1]["seed"] == 11


@pytest.mark.parametrize("env_id", list(IDS))
def test_the_registered_ids_pass_the_checker(env_id):
    env = gymnasium.make(f"rhonn_mj.envs:{env_id}", overrides=SHORT)
    assert isinstance(env.unwrapped, TrackingEnv)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)
    # only its advice: a normalised action space, finite observation bounds (docs/gymnasium.md)
    advice = ("symmetric and normalized space", "space minimum value is -infinity",
              "space maximum value is infinity")  # fmt: skip
    others = [str(w.message) for w in caught if not any(a in str(w.message) for a in advice)]
    assert not others
    rho = env.unwrapped.rho
    assert env.observation_space.shape == (rho + 3,) and env.action_space.shape == (1,)
    lo, hi = env.unwrapped.setup.plant.ctrl_range
    assert (env.action_space.low[0], env.action_space.high[0]) == (lo, hi)
    env.close()


def test_the_ids_run_their_experiments():
    arm = gymnasium.make("rhonn_mj.envs:ArmTracking-v0", overrides=SHORT).unwrapped
    heli = gymnasium.make("rhonn_mj.envs:HeliYawTracking-v0", overrides=SHORT).unwrapped
    assert (arm.config.name, heli.config.name) == ("paper_sim1", "heli_course")
    assert (arm.rho, heli.rho) == (2, 3)


def test_the_observation_is_what_a_controller_sees_and_the_truth_is_in_info():
    env = make_env(ARM, true_dynamics=True)
    obs, info = env.reset(seed=0)
    ref = env.setup.reference
    np.testing.assert_array_equal(obs, [0.0, 0.0, *ref[0]])
    obs, reward, _, _, info = env.step(np.array([1.0]))
    np.testing.assert_array_equal(obs[2:], ref[1])
    assert obs[0] == env.dt and reward == pytest.approx(-((ref[1, 0] - obs[1]) ** 2) * env.dt)
    assert set(info) >= {"x_true", "tracking_error", "f_true", "g_true", "status"}
    assert info["g_true"] == pytest.approx(2.0)  # the arm: 1 / (m l^2 / 3 + ...) = 2 (README)
    assert info["tracking_error"] == ref[1, 0] - info["x_true"][0]


def test_a_diverging_episode_terminates_by_the_loops_rule():
    env = make_env([*ARM, "metrics.divergence_bound=0.5"])
    env.reset(seed=0)
    for _ in range(env.steps):
        _, _, terminated, truncated, info = env.step(np.array([30.0]))
        if terminated:
            break
    assert terminated and not truncated and info["status"] == "diverged"
    assert abs(info["tracking_error"]) > 0.5
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.array([0.0]))


@pytest.mark.parametrize(
    "action, message",
    [
        (np.array([np.nan]), "must be finite, got nan"),
        (np.array([np.inf]), "must be finite, got inf"),
        (np.zeros(2), r"shape \(1,\), got shape \(2,\)"),
        (np.zeros((1, 1)), r"got shape \(1, 1\)"),
        ("up", "got 'up'"),
        (None, "got None"),
    ],
)
def test_a_bad_action_is_one_line_naming_it_and_the_plant_is_untouched(action, message):
    env = make_env(ARM)
    env.reset(seed=0)
    before = env.setup.plant.data.time
    with pytest.raises(ValueError, match=message) as err:
        env.step(action)
    assert "\n" not in str(err.value) and str(err.value).startswith("action")
    assert env.setup.plant.data.time == before and env._k == 0
    env.step(np.array([0.0]))  # and the episode goes on


def test_an_action_outside_the_range_is_clipped():
    env = make_env(ARM)
    env.reset(seed=0)
    env.step(np.array([1e3]))
    assert env.setup.plant.data.ctrl[env.setup.plant.actuator_id] == env.action_space.high[0]


def test_bad_settings_are_one_line_before_any_step():
    with pytest.raises(ValueError, match="sim.durationx"):
        make_env(["sim.durationx=1"])
    with pytest.raises(ValueError, match="config_dir: no such directory"):
        make_env(ARM, config_dir="/no/such/dir")
    with pytest.raises(ValueError, match="render_mode"):
        make_env(ARM, render_mode="human")


def test_the_policy_refuses_what_is_not_a_controller():
    with pytest.raises(ValueError, match="is not a controller"):
        ControllerPolicy(object())
    policy = ControllerPolicy(rhonn_mj.make_controller(ARM))
    with pytest.raises(ValueError, match=r"observation of shape \(5,\)"):
        policy(np.zeros(4))


def test_the_docs_page_runs():
    ns = run_page("gymnasium.md")
    assert len(ns["inputs"]) == 2000 and ns["inputs"] == list(ns["suite"].u)
    assert ns["episode_return"] < 0
