"""The figure-eight of the study's chapters 2–4 (its shape an ASSUMPTION, docs/assumptions.md).

TOML ``type = "figure-eight"``."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.core import field_error
from .base import Trajectory, quintic


@dataclass(frozen=True)
class FigureEight(Trajectory):
    """Gerono lemniscate x = A_x sin θ, y = A_y sin 2θ, θ = 2π s(t/T) (ASSUMPTION, docs/assumptions.md).

    Parameters
    ----------
    period : float
        T, s (the study's 19 s and 10 s).
    ax, ay : float
        Half-width and half-height, m.
    """

    type = "figure-eight"
    period: float = 19.0
    ax: float = 0.10
    ay: float = 0.05

    def __post_init__(self):
        self._positive("period")
        for name in ("ax", "ay"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0:
                raise field_error(f"trajectory.{name}", ">= 0 m", v)

    @property
    def duration(self):
        return self.period

    def sample(self, t):
        t = np.asarray(t, float)
        s, ds, dds = quintic(t / self.period)
        th = 2 * math.pi * s
        dth = 2 * math.pi * ds / self.period
        ddth = 2 * math.pi * dds / self.period**2
        pos = np.stack([self.ax * np.sin(th), self.ay * np.sin(2 * th)], axis=1)
        vel = np.stack([self.ax * np.cos(th) * dth, 2 * self.ay * np.cos(2 * th) * dth], axis=1)
        acc = np.stack(
            [
                self.ax * (np.cos(th) * ddth - np.sin(th) * dth**2),
                2 * self.ay * (np.cos(2 * th) * ddth - 2 * np.sin(2 * th) * dth**2),
            ],
            axis=1,
        )
        return pos, vel, acc
