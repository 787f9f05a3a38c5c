"""The end-effector held still (the at-rest test): TOML ``type = "hold"``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import Trajectory


@dataclass(frozen=True)
class Hold(Trajectory):
    """The end-effector held at its start point for ``time`` s (the at-rest test, docs/design.md: equilibrium start)."""

    type = "hold"
    time: float = 5.0

    def __post_init__(self):
        self._positive("time")

    @property
    def duration(self):
        return self.time

    def sample(self, t):
        z = np.zeros((len(np.asarray(t)), 2))
        return z, z.copy(), z.copy()
