"""Train a balancing policy with Stable-Baselines3's PPO and compare it with the study's law.

Not run in CI (it takes minutes to hours): ``pip install 'aerobalance[gym]' 'stable-baselines3>=2,<3'``,
then ``python examples/train_ppo.py --steps 200000``. The policy commands the sliding battery's
rate; the arm tracks the figure-eight through the generalized Jacobian as in every run. At the
end, one episode of the trained policy and one of the study's static law (the NaN action: the
scenario's own row) on the same scenario are scored by the environment's reward, the largest
|roll| and the largest EE error (docs/ecosystem.md, "Gymnasium environment").
"""

from __future__ import annotations

import argparse
import math

import gymnasium
import numpy as np

import aerobalance.gym  # noqa: F401  (registers aerobalance/Balance-v0)


def score(env, policy) -> dict:
    """Return, max |roll| (deg) and max EE error (mm) of one episode of ``policy(obs)``."""
    obs, _ = env.reset(seed=0)
    total, roll, ee = 0.0, 0.0, 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        roll = max(roll, abs(obs[2]))
        ee = max(ee, float(np.hypot(obs[-2], obs[-1])))
        if terminated or truncated:
            return {"return": total, "max_roll_deg": math.degrees(roll), "max_ee_mm": 1e3 * ee, "end": info["cause"]}


def main() -> None:
    from stable_baselines3 import PPO

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="sliding-battery")
    parser.add_argument("--duration", type=float, default=5.0, help="episode length, s")
    parser.add_argument("--steps", type=int, default=200_000, help="training steps")
    args = parser.parse_args()
    make = lambda: gymnasium.make("aerobalance/Balance-v0", scenario=args.scenario, duration=args.duration)  # noqa: E731
    model = PPO("MlpPolicy", make(), verbose=1, seed=0)
    model.learn(total_timesteps=args.steps)
    env = make()
    learned = score(env, lambda obs: model.predict(obs, deterministic=True)[0])
    study = score(env, lambda obs: np.full(env.action_space.shape, np.nan))
    for name, s in (("PPO", learned), ("study's law", study)):
        print(
            f"{name:12s} return {s['return']:12.1f}  max|roll| {s['max_roll_deg']:.4f}°  "
            f"max EE error {s['max_ee_mm']:.3f} mm  ({s['end']})"
        )


if __name__ == "__main__":
    main()
