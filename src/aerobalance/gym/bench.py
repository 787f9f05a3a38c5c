"""Environment steps per second, single and vectorised (``aerobalance bench --gym``): measured,
never asserted in tests."""

from __future__ import annotations

import time

import numpy as np

from .env import BalanceEnv, BalanceVectorEnv


def single_steps_per_second(scenario: str = "sliding-battery", steps: int = 20_000) -> float:
    """Steps per second of one :class:`BalanceEnv` (``env.step`` from Python, random actions)."""
    env = BalanceEnv(scenario, duration=steps * 1e-3 + 1.0)  # one episode longer than the timing
    env.reset(seed=0)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(steps)]
    env.step(actions[0])  # compiled on the first call
    t0 = time.perf_counter()
    for a in actions[1:]:
        env.step(a)
    return (steps - 1) / (time.perf_counter() - t0)


def vector_steps_per_second(num_envs: int = 1000, scenario: str = "sliding-battery", calls: int = 200) -> float:
    """Environment steps per second of a :class:`BalanceVectorEnv` of ``num_envs`` copies."""
    env = BalanceVectorEnv(num_envs, scenario, duration=calls * 1e-3 + 1.0)
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-0.3, 0.3, size=(calls, num_envs, 1))
    env.step(actions[0])
    t0 = time.perf_counter()
    for a in actions[1:]:
        env.step(a)
    return (calls - 1) * num_envs / (time.perf_counter() - t0)
