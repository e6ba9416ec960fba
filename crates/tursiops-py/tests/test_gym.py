"""tursiops/DolphinHeading-v0 and its vector version."""

import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import tursiops.gym
from tursiops.gym import ENV_ID, DolphinHeadingEnv, DolphinHeadingVectorEnv


def test_check_env_passes_without_warnings():
    env = gym.make(ENV_ID).unwrapped
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env)


def test_an_episode_is_60_s_in_300_steps_then_truncated():
    env = DolphinHeadingEnv()
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    for i in range(300):
        obs, r, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)
        assert -1.03 <= r <= 0.0 and not terminated
        assert truncated == (i == 299)
    assert info["time_s"] == pytest.approx(60.0)


def rollout(env, seed, actions, options=None):
    obs, info = env.reset(seed=seed, options=options)
    out = [obs]
    rewards = []
    for a in actions:
        obs, r, _, _, _ = env.step(a)
        out.append(obs)
        rewards.append(r)
    return np.array(out), np.array(rewards), info


def test_seeding_is_reproducible():
    actions = np.random.default_rng(1).uniform(-1, 1, (40, 2))
    a = rollout(DolphinHeadingEnv(), 7, actions)
    b = rollout(DolphinHeadingEnv(), 7, actions)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    c = rollout(DolphinHeadingEnv(), 8, actions)
    assert c[2]["target_rad"] != a[2]["target_rad"]
    # The target is uniform in [-pi, pi) and drawn from the seeded generator.
    env = DolphinHeadingEnv()
    targets = [env.reset(seed=s)[1]["target_rad"] for s in range(200)]
    assert -math.pi <= min(targets) < -2.5 and 2.5 < max(targets) < math.pi


def test_the_task_is_mirror_symmetric():
    actions = np.random.default_rng(2).uniform(-1, 1, (60, 2))
    left, rl, _ = rollout(DolphinHeadingEnv(), 0, actions, {"target_deg": 70})
    right, rr, _ = rollout(DolphinHeadingEnv(), 0, -actions, {"target_deg": -70})
    # sin(error), yaw rate, sway and head angle change sign; the fins swap sides.
    mirror = right.copy()
    mirror[:, [0, 2, 4, 5]] *= -1
    mirror[:, [6, 7]] = right[:, [7, 6]]
    np.testing.assert_allclose(mirror, left, atol=1e-5)
    np.testing.assert_allclose(rr, rl, atol=1e-9)


def test_each_actuator_turns_the_robot_towards_its_side():
    for action, sign in (([1, 0], 1), ([-1, 0], -1), ([0, 1], 1), ([0, -1], -1)):
        env = DolphinHeadingEnv()
        env.reset(seed=0)
        for _ in range(100):
            obs, *_ = env.step(np.array(action, dtype=np.float32))
        assert sign * obs[2] > 0.05, (action, obs[2])  # yaw rate, rad/s


def test_holding_the_heading_is_rewarded_more_than_not():
    env = DolphinHeadingEnv()
    # A proportional steer on the heading error beats doing nothing.
    obs, _ = env.reset(seed=3, options={"target_deg": 90})
    steer = 0.0
    for _ in range(300):
        e = math.atan2(obs[0], obs[1])
        obs, r, *_ = env.step(np.clip([2 * e - 0.5 * obs[2], 2 * e], -1, 1))
        steer += r
    _, idle, _ = rollout(DolphinHeadingEnv(), 3, np.zeros((300, 2)), {"target_deg": 90})
    assert steer > idle.sum() + 50


def test_out_of_range_actions_are_clipped():
    a = rollout(DolphinHeadingEnv(), 0, np.full((10, 2), 5.0))
    b = rollout(DolphinHeadingEnv(), 0, np.full((10, 2), 1.0))
    np.testing.assert_array_equal(a[0], b[0])
    env = DolphinHeadingEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([math.nan, 0.0]))


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match="step_s"):
        DolphinHeadingEnv(step_s=0)
    with pytest.raises(ValueError, match="fin_max_deg"):
        DolphinHeadingEnv(fin_max_deg=-1)
    with pytest.raises(ValueError, match="no/such.toml: cannot read"):
        DolphinHeadingEnv(model="no/such.toml")
    with pytest.raises(ValueError, match="num_envs"):
        DolphinHeadingVectorEnv(num_envs=0)
    with pytest.raises(ValueError, match="'target'.*target_deg"):
        DolphinHeadingEnv().reset(seed=0, options={"target": 90})


def test_the_vector_env_steps_the_same_robots_as_single_envs():
    n = 5
    targets = [-150, -40, 0, 35, 120]
    actions = np.random.default_rng(4).uniform(-1, 1, (30, n, 2)).astype(np.float32)
    venv = DolphinHeadingVectorEnv(num_envs=n, threads=2)
    obs, info = venv.reset(seed=0)
    assert obs.shape == (n, 8) and venv.observation_space.contains(obs)
    # Put each robot on a known target, then compare with single environments.
    venv._targets[:] = np.radians(targets)
    venv._tasks.reset(list(range(n)), venv._targets.tolist())
    singles = [DolphinHeadingEnv() for _ in range(n)]
    for e, t in zip(singles, targets):
        e.reset(seed=0, options={"target_deg": t})
    for a in actions:
        vo, vr, vterm, vtrunc, _ = venv.step(a)
        for i, e in enumerate(singles):
            so, sr, _, strunc, _ = e.step(a[i])
            np.testing.assert_array_equal(vo[i], so)
            assert vr[i] == sr and vtrunc[i] == strunc


def test_the_vector_env_autoresets_on_the_next_step():
    venv = DolphinHeadingVectorEnv(num_envs=3, episode_s=1.0, step_s=0.2)
    venv.reset(seed=1)
    truncs = []
    for _ in range(5):
        obs, r, term, trunc, info = venv.step(np.zeros((3, 2)))
        truncs.append(trunc.copy())
    assert truncs[-1].all() and not any(t.any() for t in truncs[:-1])
    old = info["target_rad"].copy()
    obs, r, term, trunc, info = venv.step(np.ones((3, 2)))
    assert (r == 0).all() and not trunc.any() and not term.any()
    assert (info["time_s"] == 0).all()
    assert (info["target_rad"] != old).all()
    assert (obs[:, 5:] == 0).all()  # the robots are back at their start, joints level
    obs, r, term, trunc, info = venv.step(np.ones((3, 2)))
    assert (info["time_s"] > 0).all() and (r < 0).all()


def test_make_vec_uses_the_vector_entry_point():
    envs = gym.make_vec(ENV_ID, num_envs=4, vectorization_mode="vector_entry_point")
    assert isinstance(envs.unwrapped, DolphinHeadingVectorEnv)
    obs, _ = envs.reset(seed=0)
    obs, r, term, trunc, _ = envs.step(envs.action_space.sample())
    assert obs.shape == (4, 8) and r.shape == (4,) and np.isfinite(obs).all()
    envs.close()


def test_the_default_time_step_is_close_to_a_fine_one():
    # The documented accuracy of dt = 5 ms: within 0.01 of a 0.5 ms run in every
    # observation over an episode of random actions.
    actions = np.random.default_rng(5).uniform(-1, 1, (300, 2))
    coarse, _, _ = rollout(DolphinHeadingEnv(), 0, actions, {"target_deg": 100})
    fine, _, _ = rollout(DolphinHeadingEnv(dt=0.0005), 0, actions, {"target_deg": 100})
    assert np.abs(coarse - fine).max() < 0.01
    assert np.abs(coarse - fine).max() > 0  # a different step, a different run
