"""Payload-picking trajectory (study §5.2, Fig. 5.2; docs/assumptions.md "picking path").

One straight segment: approach the payload, stop, grasp, then retreat back along the same line,
very slowly until the payload has left its contact spring and faster afterwards, ending at rest.
TOML ``type = "picking"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.core import field_error
from .base import Trajectory, quintic

# the rise m_l g / k_s (m) that unloads the contact spring for the default payload
# (0.5 kg, 1000 N/m, g = 9.81 m/s²; study §5.2)
DEFAULT_LIFT_RISE = 0.5 * 9.81 / 1000.0


def _hermite5(h, start, end):
    """Coefficients c0…c5 (ascending powers of t − t₀) of the quintic on [0, h] that matches
    (s, ṡ, s̈) = ``start`` at 0 and ``end`` at h: the one join that keeps s C² on both sides."""
    m = np.array(
        [
            [1, 0, 0, 0, 0, 0],
            [0, 1, 0, 0, 0, 0],
            [0, 0, 2, 0, 0, 0],
            [1, h, h**2, h**3, h**4, h**5],
            [0, 1, 2 * h, 3 * h**2, 4 * h**3, 5 * h**4],
            [0, 0, 2, 6 * h, 12 * h**2, 20 * h**3],
        ],
        float,
    )
    return np.linalg.solve(m, np.concatenate([start, end]))


@dataclass(frozen=True)
class Picking(Trajectory):
    """Approach, grasp and lift along one line (study §5.2; its numbers, docs/assumptions.md).

    The path is p(t) = a·s_q(t/t_g) for the approach (a = ``approach``, s_q the rest-to-rest
    quintic), then p(t) = a − u·s(t) for the retreat, u = a/|a|, with the distance travelled
    back s(t) in two C² pieces:

    * slow, t_g ≤ t ≤ t_l: s = j (t − t_g)³/6, a constant jerk j chosen so that the
      end-effector has risen by ``lift_rise`` at t_l (s(t_l) = lift_rise/|u_y|). Its velocity
      and acceleration start at zero, matching the approach's rest at the grasp;
    * fast, t_l ≤ t ≤ T: the quintic that starts with the slow piece's s, ṡ, s̈ at t_l and ends
      at rest at s = ``retreat``·|a| at T.

    Position, velocity and acceleration are therefore continuous everywhere (only the jerk
    jumps, at t_g and t_l). After T the end-effector holds still.

    Parameters
    ----------
    approach : (float, float)
        a, the approach displacement from the start point, m (world axes; the study's "almost
        6 cm in x and 4 cm in y"). Its y component must be negative: the payload lies below.
    grasp_time : float
        t_g, s: end of the approach, rest, grasp (study: 8.5 s). The scenario's
        ``payload.grasp_time`` should equal it.
    lift_time : float
        t_l, s: end of the slow retreat; the payload leaves the spring there if the
        end-effector tracks exactly (study: lift-off at ≈ 14.95 s).
    total_time : float
        T, s: the end-effector is back at rest (study: 20 s); also the run's duration.
    lift_rise : float
        Rise of the end-effector during the slow piece, m. The default is m_l g/k_s of the
        default payload (4.905 mm), the spring's stretch at equilibrium: the contact force
        reaches zero exactly at t_l.
    retreat : float
        Distance travelled back, as a fraction of |a| (1: back to the start point).
    """

    type = "picking"
    approach: tuple[float, float] = (0.06, -0.04)
    grasp_time: float = 8.5
    lift_time: float = 14.95
    total_time: float = 20.0
    lift_rise: float = DEFAULT_LIFT_RISE
    retreat: float = 1.0

    def __post_init__(self):
        for name in ("grasp_time", "lift_time", "total_time", "lift_rise", "retreat"):
            self._positive(name)
        a = self.approach
        if len(a) != 2 or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in a) or not a[1] < 0:
            raise field_error("trajectory.approach", "two finite numbers (m), the second < 0", a)
        if not self.grasp_time < self.lift_time < self.total_time:
            raise field_error(
                "trajectory.lift_time",
                f"in ({self.grasp_time}, {self.total_time}) s (between grasp_time and total_time)",
                self.lift_time,
            )
        if self._slow_distance() >= self.retreat * self._length():
            raise field_error(
                "trajectory.lift_rise",
                f"< {self.retreat * abs(a[1]):.4g} m (the rise of the whole retreat)",
                self.lift_rise,
            )
        # the fast piece must not reverse (a velocity below zero would push the payload back down)
        t = np.linspace(0.0, self.total_time - self.lift_time, 2001)
        v = np.polyval(np.polyder(self._fast()[::-1]), t)
        if v.min() < -1e-12:
            raise field_error(
                "trajectory.lift_time",
                "a value whose fast retreat does not reverse (change lift_time, lift_rise or retreat)",
                self.lift_time,
            )

    @property
    def duration(self):
        return self.total_time

    def _length(self) -> float:
        return math.hypot(*self.approach)

    def _slow_distance(self) -> float:
        """s(t_l), m: the distance along the line that raises the end-effector by lift_rise."""
        return self.lift_rise * self._length() / abs(self.approach[1])

    def _jerk(self) -> float:
        return 6.0 * self._slow_distance() / (self.lift_time - self.grasp_time) ** 3

    def _fast(self) -> np.ndarray:
        h = self.lift_time - self.grasp_time
        j = self._jerk()
        start = [j * h**3 / 6, j * h**2 / 2, j * h]
        return _hermite5(self.total_time - self.lift_time, start, [self.retreat * self._length(), 0.0, 0.0])

    def retreat_distance(self, t):
        """s(t), ṡ(t), s̈(t): distance travelled back from the grasp point (m, m/s, m/s²)."""
        t = np.asarray(t, float)
        s, ds, dds = (np.zeros_like(t) for _ in range(3))
        j = self._jerk()
        slow = (t > self.grasp_time) & (t <= self.lift_time)
        tau = t[slow] - self.grasp_time
        s[slow], ds[slow], dds[slow] = j * tau**3 / 6, j * tau**2 / 2, j * tau
        fast = t > self.lift_time
        tau = np.minimum(t[fast], self.total_time) - self.lift_time
        c = self._fast()[::-1]
        # clipping τ at T − t_l holds the end point: the quintic ends there with ṡ = s̈ = 0
        s[fast], ds[fast], dds[fast] = (np.polyval(np.polyder(c, d), tau) for d in range(3))
        return s, ds, dds

    def sample(self, t):
        t = np.asarray(t, float)
        a = np.asarray(self.approach, float)
        u = a / self._length()
        sq, dsq, ddsq = quintic(t / self.grasp_time)  # clipped: (1, 0, 0) after the grasp
        s, ds, dds = self.retreat_distance(t)
        pos = np.outer(sq, a) - np.outer(s, u)
        vel = np.outer(dsq / self.grasp_time, a) - np.outer(ds, u)
        acc = np.outer(ddsq / self.grasp_time**2, a) - np.outer(dds, u)
        return pos, vel, acc
