"""Straight-line trajectory from rest, the workspace scans' path (study §3.4, Fig. 3.9; docs/assumptions.md).

The end-effector starts at rest, accelerates along direction θ with the parabolic pulse
a(t) = 6 v t (T_a − t)/T_a³ (0 ≤ t < T_a), so that its speed rises smoothly to v, and then moves
at constant speed v without end. With τ = t/T_a:

    ṡ(t) = v (3τ² − 2τ³),  s(t) = v T_a (τ³ − τ⁴/2)       for t < T_a,
    ṡ(t) = v,               s(t) = v (t − T_a/2)           for t ≥ T_a.

The study gives only the shape and "twice the speed in half the time"; the values of the slow
(0.10 m/s, 2 s) and fast (0.20 m/s, 1 s) profiles are docs/assumptions.md assumptions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.core import field_error
from .base import Trajectory

SLOW = dict(speed=0.10, accel_time=2.0)  # ASSUMPTION, docs/assumptions.md
FAST = dict(speed=0.20, accel_time=1.0)  # ASSUMPTION, docs/assumptions.md: twice the speed in half the time
PROFILES = {"slow": SLOW, "fast": FAST}


@dataclass(frozen=True)
class Line(Trajectory):
    """A straight line from rest along ``direction_deg`` (study §3.4).

    Parameters
    ----------
    direction_deg : float
        θ, degrees counter-clockwise from the world +x axis.
    speed : float
        v, the cruise speed, m/s.
    accel_time : float
        T_a, the length of the acceleration pulse, s.
    time : float
        The longest run, s: the line itself has no end, so a run stops at its first stop
        criterion or here (cause ``completed``).
    """

    type = "line"
    direction_deg: float = 0.0
    speed: float = SLOW["speed"]
    accel_time: float = SLOW["accel_time"]
    time: float = 30.0

    def __post_init__(self):
        v = self.direction_deg
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise field_error("trajectory.direction_deg", "a finite angle in degrees", v)
        for name in ("speed", "accel_time", "time"):
            self._positive(name)

    @classmethod
    def slow(cls, direction_deg: float = 0.0, time: float = 30.0) -> Line:
        """The study's slow profile: v = 0.10 m/s reached in T_a = 2 s."""
        return cls(direction_deg, time=time, **SLOW)

    @classmethod
    def fast(cls, direction_deg: float = 0.0, time: float = 30.0) -> Line:
        """The study's fast profile: v = 0.20 m/s reached in T_a = 1 s."""
        return cls(direction_deg, time=time, **FAST)

    @property
    def duration(self):
        return self.time

    def distance(self, t):
        """Path length s(t) travelled along the line (m), with ṡ and s̈ (m/s, m/s²)."""
        t = np.asarray(t, float)
        v, ta = self.speed, self.accel_time
        tau = np.clip(t / ta, 0.0, 1.0)
        ramp = t < ta
        s = np.where(ramp, v * ta * (tau**3 - 0.5 * tau**4), v * (t - 0.5 * ta))
        ds = np.where(ramp, v * (3 * tau**2 - 2 * tau**3), v)
        dds = np.where(ramp, 6 * v * t * (ta - t) / ta**3, 0.0)
        return s, ds, dds

    def sample(self, t):
        s, ds, dds = self.distance(t)
        th = math.radians(self.direction_deg)
        u = np.array([math.cos(th), math.sin(th)])
        return np.outer(s, u), np.outer(ds, u), np.outer(dds, u)
