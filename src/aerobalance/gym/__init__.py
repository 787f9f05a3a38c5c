"""A Gymnasium environment of the UAM (docs/ecosystem.md, "Gymnasium environment"): the optional
extra ``gym``. Importing this package registers ``aerobalance/Balance-v0``::

    import gymnasium
    import aerobalance.gym  # noqa: F401  (registers the ids)

    env = gymnasium.make("aerobalance/Balance-v0", scenario="sliding-battery")
"""

from __future__ import annotations

import gymnasium

from .env import BalanceEnv

__all__ = ["BalanceEnv"]

ENV_ID = "aerobalance/Balance-v0"
if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="aerobalance.gym.env:BalanceEnv", kwargs={"scenario": "sliding-battery"})
