"""The Gymnasium environment: the compiled loop one step at a time."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import aerobalance.gym  # noqa: E402,F401  (registers the ids)
from aerobalance.gym import BalanceEnv  # noqa: E402
from aerobalance.presets import preset  # noqa: E402
from aerobalance.simulate import Runner  # noqa: E402

DURATION = 0.5  # s


def episode(env, actions=None, seed=None):
    """(observations, rewards, final info) of one episode; NaN actions unless ``actions(k)``."""
    obs, info = env.reset(seed=seed)
    observations, rewards = [obs], []
    k = 0
    while True:
        action = np.full(env.action_space.shape, np.nan) if actions is None else actions(k)
        obs, reward, terminated, truncated, info = env.step(action)
        observations.append(obs)
        rewards.append(reward)
        k += 1
        if terminated or truncated:
            return np.array(observations), np.array(rewards), info


@pytest.mark.parametrize("name", ["sliding-battery", "pendulum", "dynamic-sliding-battery", "reaction-wheel"])
def test_with_the_study_law_as_policy_the_episode_is_the_preset_run(name):
    scenario = preset(name, duration=10).replace(duration=DURATION)
    env = gymnasium.make("aerobalance/Balance-v0", scenario=scenario)
    _, _, info = episode(env)
    runner = Runner()
    _, compiled = runner.compile(scenario)
    log, cause, _, _ = runner.run(compiled)
    assert info["cause"] == "completed" and cause == 0
    np.testing.assert_array_equal(env.unwrapped.logged(), log)


def test_commanding_the_law_rates_reproduces_the_run():
    # the balancer commanded, step by step, with the rates the law gave in the preset's run
    scenario = preset("sliding-battery", duration=10).replace(duration=DURATION)
    runner = Runner()
    log = runner.run(runner.compile(scenario)[1])[0]
    env = BalanceEnv(scenario)
    column = log.shape[1] - 3 * scenario.model.n_joints + scenario.model.joint_index("qc")  # qc's rate
    episode(env, actions=lambda k: log[k, column : column + 1])
    np.testing.assert_allclose(env.logged(), log, rtol=1e-9, atol=1e-12)


def test_it_passes_the_gymnasium_checker():
    from gymnasium.utils.env_checker import check_env

    check_env(BalanceEnv("sliding-battery", duration=0.05, randomise={"mass": 0.1}), skip_render_check=True)


def test_the_same_seed_gives_the_same_episode_and_another_seed_another():
    env = BalanceEnv("sliding-battery", duration=0.2, randomise={"mass": 0.1})
    env.action_space.seed(3)
    actions = [env.action_space.sample() for _ in range(201)]
    first = episode(env, lambda k: actions[k], seed=7)
    again = episode(env, lambda k: actions[k], seed=7)
    other = episode(env, lambda k: actions[k], seed=8)
    for a, b in zip(first[:2], again[:2]):
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(first[0], other[0])


def test_a_scenario_without_a_commanded_balancer_is_refused():
    with pytest.raises(ValueError, match="no balancer commanded by its rate"):
        BalanceEnv("initial-2r")


def test_the_vector_env_steps_each_copy_as_the_single_env_does():
    from aerobalance.gym.env import BalanceVectorEnv

    vec = BalanceVectorEnv(3, "sliding-battery", duration=0.1)
    single = BalanceEnv("sliding-battery", duration=0.1)
    rng = np.random.default_rng(1)
    actions = rng.uniform(-0.3, 0.3, size=(101, 3, 1))
    actions[:, 0] = np.nan  # copy 0 follows the study's law
    obs, _ = vec.reset(seed=0)
    batches = [obs]
    for k in range(101):
        obs, rewards, terminated, truncated, _ = vec.step(actions[k])
        batches.append(obs)
    assert truncated.all() and not terminated.any()
    batches = np.array(batches)
    for i in range(3):
        observations, _, info = episode(single, lambda k, i=i: actions[k, i])
        assert info["cause"] == "completed"
        np.testing.assert_array_equal(batches[:, i], observations)
    # the next step resets every copy (next-step autoreset): the start observation, reward 0
    obs, rewards, terminated, truncated, _ = vec.step(actions[0])
    np.testing.assert_array_equal(obs, np.tile(batches[0, 0], (3, 1)))
    assert not rewards.any() and not (terminated | truncated).any()


def test_the_vector_env_gives_the_same_numbers_in_one_thread_or_two():
    from aerobalance.gym.env import BalanceVectorEnv

    actions = np.random.default_rng(2).uniform(-0.3, 0.3, size=(20, 300, 1))
    out = []
    for threads in (1, 2):
        vec = BalanceVectorEnv(300, "sliding-battery", duration=0.05, threads=threads)
        vec.reset(seed=0)
        out.append(np.array([vec.step(a)[0] for a in actions]))
        vec.close()
    np.testing.assert_array_equal(out[0], out[1])
