"""End-effector trajectories: position, velocity and acceleration offsets from the start point.

Every trajectory is a frozen dataclass with ``type`` (its TOML name), ``duration`` (s; the run
ends there unless the scenario says otherwise) and ``sample(t) -> (pos, vel, acc)``, arrays of
shape (len(t), 2) in m, m/s, m/s², world axes, relative to the start end-effector point.
They are sampled once, before the compiled loop runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..model.core import field_error
from ..model.io import dataclass_from_dict, dataclass_to_dict

TRAJECTORIES: dict[str, type] = {}


def register(cls):
    TRAJECTORIES[cls.type] = cls
    return cls


def quintic(tau):
    """s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on [0, 1] (clipped) with ds/dτ and d²s/dτ² (rest to rest)."""
    tau = np.clip(tau, 0.0, 1.0)
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    ds = 30 * tau**2 * (1 - tau) ** 2
    dds = 60 * tau * (1 - tau) * (1 - 2 * tau)
    return s, ds, dds


@dataclass(frozen=True)
class Trajectory:
    type: ClassVar[str] = ""

    @property
    def duration(self) -> float:
        raise NotImplementedError

    def sample(self, t):
        raise NotImplementedError

    def to_dict(self) -> dict:
        return dataclass_to_dict(self, type=self.type)

    def _positive(self, name):
        v = getattr(self, name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0 or not math.isfinite(v):
            raise field_error(f"trajectory.{name}", "> 0", v)


@register
@dataclass(frozen=True)
class FigureEight(Trajectory):
    """Gerono lemniscate x = A_x sin θ, y = A_y sin 2θ, θ = 2π s(t/T) (ASSUMPTION, DESIGN §4).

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
        acc = np.stack([self.ax * (np.cos(th) * ddth - np.sin(th) * dth**2),
                        2 * self.ay * (np.cos(2 * th) * ddth - 2 * np.sin(2 * th) * dth**2)], axis=1)
        return pos, vel, acc


@register
@dataclass(frozen=True)
class Hold(Trajectory):
    """The end-effector held at its start point for ``time`` s (the at-rest test, DESIGN §9 D3)."""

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


def trajectory_from_dict(d: dict) -> Trajectory:
    if not isinstance(d, dict) or d.get("type") not in TRAJECTORIES:
        raise field_error("trajectory.type", f"one of {sorted(TRAJECTORIES)}", d.get("type") if isinstance(d, dict) else d)
    cls = TRAJECTORIES[d["type"]]
    return dataclass_from_dict(cls, d, "trajectory", f"a parameter of '{cls.type}'", skip=("type",))


# trajectory modules register themselves on import
from . import line, picking  # noqa: E402,F401
