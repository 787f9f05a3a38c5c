"""The trajectory contract: a frozen dataclass of offsets from the start end-effector point.

Every trajectory is a frozen dataclass with ``type`` (its TOML name), ``duration`` (s; the run
ends there unless the scenario says otherwise) and ``sample(t) -> (pos, vel, acc)``, arrays of
shape (len(t), 2) in m, m/s, m/s², world axes, relative to the start end-effector point.
They are sampled once, before the compiled loop runs. ``continuity`` is the order k for which
the position is C^k (2: velocity and acceleration continuous); the conformance checks of
:mod:`aerobalance.trajectories.checks` hold every registered trajectory to it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from ..model.core import field_error
from ..model.io import dataclass_to_dict


def quintic(tau: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on [0, 1] (clipped) with ds/dτ and d²s/dτ² (rest to rest)."""
    tau = np.clip(tau, 0.0, 1.0)
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    ds = 30 * tau**2 * (1 - tau) ** 2
    dds = 60 * tau * (1 - tau) * (1 - 2 * tau)
    return s, ds, dds


@dataclass(frozen=True)
class Trajectory:
    """Base class of the end-effector trajectories (see the module docstring for the contract)."""

    type: ClassVar[str] = ""
    continuity: ClassVar[int] = 2

    @property
    def duration(self) -> float:
        raise NotImplementedError

    def sample(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        raise NotImplementedError

    def to_dict(self) -> dict[str, Any]:
        return dataclass_to_dict(self, type=self.type)

    def _positive(self, name: str) -> None:
        v = getattr(self, name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0 or not math.isfinite(v):
            raise field_error(f"trajectory.{name}", "> 0", v)
