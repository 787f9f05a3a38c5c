"""The balancing laws of the study (DESIGN §3.5–3.7) and the zero-reaction-torque row (§3.6)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import kinematics as kin
from ..model.core import field_error
from .base import (ROW_COG, ROW_DYNAMIC_SLIDER, ROW_PENDULUM, ROW_STATIC_SLIDER, ROW_WHEEL, ROW_ZRT,
                   BalancingLaw, register)


def cog_offset(model, q, bodies) -> tuple[float, np.ndarray]:
    """(mass, CoG − r_B in world axes) of a body set (study eq. 2.2.1)."""
    mass = sum(model.body(b).mass for b in bodies)
    return mass, kin.system_cog(model, q, bodies) - np.asarray(q[:2])


def gravity_moment(model, q, bodies) -> float:
    """Moment of gravity on a body set about the UAV CoG, N·m (at rest: the set's T)."""
    mass, d = cog_offset(model, q, bodies)
    return -d[0] * mass * model.gravity


def _slider_geometry(body, path):
    if abs(body.joint.angle) > 1e-12 or body.parent != "uav":
        raise field_error(f"{path}.joint", "a slider on the UAV along its body x axis (angle 0)", body.name)
    return body.joint.origin[0] + body.com[0], body.joint.origin[1] + body.com[1]


def slider_target(model, q, law_joint: str, bodies) -> float:
    """Slider coordinate that puts the battery at x_s = −(m_arm/m_c) ⁰r_G,x (eqs 2.2.2–2.2.3)."""
    body = model.joint_body(law_joint)
    x0, r_s = _slider_geometry(body, "laws")
    m_arm, d = cog_offset(model, q, bodies)
    x_s = -m_arm / body.mass * d[0]
    phi = q[2]
    return x_s / math.cos(phi) + r_s * math.tan(phi) - x0


@register
@dataclass(frozen=True)
class StaticSlider(BalancingLaw):
    """Static sliding battery (study §2.2): the battery's weight cancels the arm's gravity moment.

    Parameters
    ----------
    joint : str
        The prismatic slider coordinate (along UAV body x, at body height r_s).
    payload : bool
        Also balance a held payload, as the mass its vertical load −F_y/g stands for at the
        end-effector (study §5.3: the static battery "balances the load"); off: the arm only.
    """

    kind = "static-slider"
    joint: str = "qc"
    payload: bool = False

    def validate(self, model, sets):
        body = self.joint_of(model, self.joint, ("prismatic",), "laws.static-slider")
        _slider_geometry(body, "laws.static-slider")
        if body.mass <= 0:
            raise field_error(f"model.bodies.{body.name}.mass", "> 0 for a counterweight", body.mass)

    def compile(self, model, sets):
        body = model.joint_body(self.joint)
        x0, r_s = _slider_geometry(body, "laws")
        return ([ROW_STATIC_SLIDER, model.joint_index(self.joint), sets.index("cog")],
                [body.mass, r_s, x0, 1.0 if self.payload else 0.0])

    def start_residuals(self, model, q, sets):
        return [q[3 + model.joint_index(self.joint)] - slider_target(model, q, self.joint, sets.names("cog"))]


@register
@dataclass(frozen=True)
class StaticPendulum(BalancingLaw):
    """Static pendulum (study §2.3): qp = arcsin(x_s/a_c) − φ for a bob hanging from the UAV.

    The study prints arcsin(a_c/x_s) + φ: a misprint and its clockwise roll (DESIGN §3.5).
    Targets beyond the reach a_c saturate; the run reports how many steps saturated.
    """

    kind = "static-pendulum"
    joint: str = "qp"

    def validate(self, model, sets):
        body = self.joint_of(model, self.joint, ("revolute",), "laws.static-pendulum")
        if body.parent != "uav" or abs(body.com[1]) > 1e-12 or body.com[0] <= 0 or body.mass <= 0:
            raise field_error("laws.static-pendulum.joint", "a pendulum on the UAV with its bob on its x axis (com = [a_c > 0, 0], mass > 0)", body.name)

    def compile(self, model, sets):
        body = model.joint_body(self.joint)
        return ([ROW_PENDULUM, model.joint_index(self.joint), sets.index("cog")],
                [body.mass, body.com[0], body.joint.angle, body.joint.origin[0], body.joint.origin[1]])

    def start_residuals(self, model, q, sets):
        body = model.joint_body(self.joint)
        m_arm, d = cog_offset(model, q, sets.names("cog"))
        x_s = -m_arm / body.mass * d[0]
        phi = q[2]
        ox = math.cos(phi) * body.joint.origin[0] - math.sin(phi) * body.joint.origin[1]
        u = (x_s - ox) / body.com[0]
        target = -math.pi / 2 + math.asin(max(-1.0, min(1.0, u))) - phi - body.joint.angle
        return [q[3 + model.joint_index(self.joint)] - target]


@register
@dataclass(frozen=True)
class CounterweightArm(BalancingLaw):
    """Dual arm (study §2.4): a second arm's CoG moves against the arm's CoG.

    Two rows drive the counterweight CoG (relative to the UAV CoG, world axes) to
    r_c* = r_c,0 − (m_arm/m_cw)(r_G − r_G,0) in x and, for ``variant='xy'``, in y too (the arm's
    vertical momentum is cancelled); for ``'x'`` its y is held. The target uses the state at k,
    so the velocity is the backward difference of eq. 2.4.2 plus a drift correction; the
    roll-rate term of eq. 2.4.3 is the base coupling every row gets through H_b⁻¹ (DESIGN §3.4).
    The study writes −ṙ_G with no mass ratio; it equals ours when the two arms weigh the same.

    Parameters
    ----------
    bodies : tuple of str
        The counterweight arm's links.
    variant : {'x', 'xy'}
    start_height : float
        Height (m) of the counterweight CoG below/above the UAV CoG at the start (the free
        parameter of the balanced start; keeps the counterweight arm bent, away from singularity).
    """

    kind = "counterweight-arm"
    n_rows = 2
    bodies: tuple[str, ...] = ("cw1", "cw2")
    variant: str = "x"
    start_height: float = -0.19

    def validate(self, model, sets):
        if self.variant not in ("x", "xy"):
            raise field_error("laws.counterweight-arm.variant", "'x' or 'xy'", self.variant)
        for b in self.bodies:
            if b not in [x.name for x in model.bodies]:
                raise field_error("laws.counterweight-arm.bodies", f"names of bodies {[x.name for x in model.bodies]}", b)
        if sum(model.body(b).mass for b in self.bodies) <= 0:
            raise field_error("laws.counterweight-arm.bodies", "bodies with total mass > 0", self.bodies)

    def compile(self, model, sets):
        return ([ROW_COG, sets.index(tuple(self.bodies)), sets.index("cog"), 1 if self.variant == "x" else 2], [])

    def start_residuals(self, model, q, sets):
        m_arm, d_arm = cog_offset(model, q, sets.names("cog"))
        m_cw, d_cw = cog_offset(model, q, self.bodies)
        return [m_cw * d_cw[0] + m_arm * d_arm[0], d_cw[1] - self.start_height]


@register
@dataclass(frozen=True)
class ReactionWheel(BalancingLaw):
    """Reaction wheel (study §3.1): q̈_RW = T_{k−1}/I_RW, so its reaction −I_RW q̈_RW cancels T.

    Parameters
    ----------
    joint : str
        The wheel's revolute coordinate; its body's inertia is I_RW.
    speed_limit : float
        Wheel speed a real motor could reach, rad/s; the excess is reported (ASSUMPTION:
        600 rad/s, about 5700 rpm).
    """

    kind = "reaction-wheel"
    joint: str = "qw"
    speed_limit: float = 600.0

    def validate(self, model, sets):
        body = self.joint_of(model, self.joint, ("revolute",), "laws.reaction-wheel")
        if body.inertia <= 0:
            raise field_error(f"model.bodies.{body.name}.inertia", "> 0 kg m^2 for a reaction wheel", body.inertia)
        if body.parent != "uav" or any(abs(v) > 1e-12 for v in (*body.joint.origin, *body.com)) or body.mass != 0:
            raise field_error("laws.reaction-wheel.joint", "a massless wheel centred on the UAV CoG", body.name)
        if not self.speed_limit > 0:
            raise field_error("laws.reaction-wheel.speed_limit", "> 0 rad/s", self.speed_limit)

    def compile(self, model, sets):
        return ([ROW_WHEEL, model.joint_index(self.joint), sets.index("torque")],
                [model.joint_body(self.joint).inertia])

    def start_residuals(self, model, q, sets):
        return [q[3 + model.joint_index(self.joint)]]

    def cancelled_static_moment(self, model, q, sets):
        return gravity_moment(model, q, sets.names("torque"))


@register
@dataclass(frozen=True)
class DynamicSlider(BalancingLaw):
    """Dynamic sliding battery (study §3.3): the battery's weight and inertial force cancel T.

    q̈_s = sign · (m_c g x_s − T)/(m_c r_s), x_s = (q_s − r_s tan φ) cos φ (DESIGN §3.7). ``sign=+1``
    is the one derived from the battery's equation of motion; −1 is the study's printed form,
    kept to show it diverges. Needs r_s < 0; the battery then oscillates at √(g/|r_s|).
    """

    kind = "dynamic-slider"
    joint: str = "qc"
    sign: float = 1.0

    def validate(self, model, sets):
        body = self.joint_of(model, self.joint, ("prismatic",), "laws.dynamic-slider")
        _, r_s = _slider_geometry(body, "laws.dynamic-slider")
        if r_s == 0:
            raise field_error(f"model.bodies.{body.name}.joint.origin[1]", "!= 0 (r_s = 0 is singular; < 0 is stable)", r_s)
        if self.sign not in (1.0, -1.0):
            raise field_error("laws.dynamic-slider.sign", "1 or -1", self.sign)

    def compile(self, model, sets):
        body = model.joint_body(self.joint)
        x0, r_s = _slider_geometry(body, "laws")
        return ([ROW_DYNAMIC_SLIDER, model.joint_index(self.joint), sets.index("torque")],
                [body.mass, r_s, x0, self.sign])

    def start_residuals(self, model, q, sets):
        return [q[3 + model.joint_index(self.joint)] - slider_target(model, q, self.joint, sets.names("torque"))]


@register
@dataclass(frozen=True)
class ZeroReactionTorque(BalancingLaw):
    """Zero reaction torque (study §3.2, extended generalized Jacobian; DESIGN §3.6).

    One row f q̇_m = b_f makes the arm side (``zrt`` bodies) exert no moment on the UAV: its
    angular momentum about r_B changes only by gravity and external forces on it. With
    ``gravity=False`` the row leaves the arm side's gravity moment to the UAV (a variant
    studied for the redundant arms, DESIGN §9 D9), and a payload's moment too (study §5).
    """

    kind = "zero-reaction-torque"
    gravity: bool = True

    def validate(self, model, sets):
        if not sets.names("zrt"):
            raise field_error("bodies.zrt", "a non-empty set of arm-side bodies", ())

    def compile(self, model, sets):
        return ([ROW_ZRT, sets.index("zrt")], [1.0 if self.gravity else 0.0])

    def start_residuals(self, model, q, sets):
        _, d = cog_offset(model, q, sets.names("zrt"))
        return [d[0]] if self.gravity else []
