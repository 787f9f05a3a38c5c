"""Preset models: the DJI S1000 UAV and the arms and mechanisms of DESIGN §4.

Only the UAV's mass and inertia, the battery mass and its offset r_s, the slider range and
the workspace limits come from the study. Every other number here is an **assumption**
(DESIGN §4, docs/assumptions.md); each is overridable in a scenario file.
"""

from __future__ import annotations

import math

from .core import Base, Body, Joint, Model, Point

HANG_DOWN = -math.pi / 2  # joint zero of joints that hang from the UAV (DESIGN §4)
UAV = Base(name="uav", mass=4.2, inertia=0.4097)  # study Table 1.1
BATTERY_MASS = 2.0        # study §2.3 (§2.2 also prints 2.2)
BATTERY_INERTIA = 7.5e-3  # ASSUMPTION: 0.20 x 0.07 m box of 2 kg
BATTERY_OFFSET = -0.03    # r_s, study §2.2
SLIDER_RANGE = (-0.125, 0.125)        # study §3.4
PRISMATIC_SPEED = 0.3                 # study §3.4
REVOLUTE_SPEED = 2.0                  # study §3.4
FIRST_REVOLUTE = (-math.pi / 2, math.pi / 2)       # ±90°, study §3.4
LATER_REVOLUTE = (-math.radians(140), math.radians(140))  # ±140°, study §3.4


def rod(name: str, parent: str, length: float, mass: float, joint: Joint) -> Body:
    """A uniform rod along its body x axis: CoG mid-link, I = m l²/12 (ASSUMPTION)."""
    return Body(name=name, parent=parent, joint=joint, mass=mass,
                inertia=mass * length**2 / 12.0, com=(length / 2.0, 0.0))


def serial_arm(parent: str, origin: tuple[float, float], lengths, masses, names,
               link_prefix: str = "link", limits: bool = True):
    """An R…R planar chain: (bodies, end point in the last link's frame)."""
    bodies = []
    prev, prev_len = parent, None
    for i, (length, mass, qn) in enumerate(zip(lengths, masses, names)):
        joint = Joint(type="revolute", name=qn,
                      origin=origin if i == 0 else (prev_len, 0.0),
                      angle=HANG_DOWN if i == 0 else 0.0,
                      position_limits=(FIRST_REVOLUTE if i == 0 else LATER_REVOLUTE) if limits else None,
                      velocity_limit=REVOLUTE_SPEED if limits else None)
        body = rod(f"{link_prefix}{i + 1}", prev, length, mass, joint)
        bodies.append(body)
        prev, prev_len = body.name, length
    return bodies, (prev, (prev_len, 0.0))


ARM_2R = dict(lengths=(0.25, 0.25), masses=(0.5, 0.5), names=("q1", "q2"))   # ASSUMPTION
ARM_3R = dict(lengths=(0.20, 0.20, 0.10), masses=(0.4, 0.4, 0.2), names=("q1", "q2", "q3"))  # ASSUMPTION


def battery(joint: str = "fixed") -> Body:
    """The battery: fixed at body point (0, r_s), or on a slider along body x at height r_s."""
    if joint == "fixed":
        j = Joint(type="fixed", origin=(0.0, BATTERY_OFFSET))
    else:
        j = Joint(type="prismatic", name="qc", origin=(0.0, BATTERY_OFFSET),
                  position_limits=SLIDER_RANGE, velocity_limit=PRISMATIC_SPEED)
    return Body(name="battery", parent="uav", joint=j, mass=BATTERY_MASS, inertia=BATTERY_INERTIA)


def _model(name: str, bodies, ee) -> Model:
    return Model(name=name, base=UAV, bodies=tuple(bodies),
                 points=(Point(name="ee", body=ee[0], position=ee[1]),))


def uam(arm: str = "2r", mechanism: str = "fixed-battery") -> Model:
    """A UAV + arm + balancing mechanism model.

    Parameters
    ----------
    arm : {'2r', '3r'}
    mechanism : {'fixed-battery', 'slider', 'pendulum', 'dual-arm', 'wheel', 'arm-on-slider'}
    """
    if arm not in ("2r", "3r"):
        raise ValueError(f"arm: must be '2r' or '3r', got {arm!r}")
    if arm == "3r" and mechanism == "dual-arm":
        raise ValueError("mechanism: 'dual-arm' is defined for the 2r arm only (the study's §2.4), got arm '3r'")
    spec = {"2r": ARM_2R, "3r": ARM_3R}[arm]
    extra = []
    arm_parent, arm_origin = "uav", (0.0, 0.0)
    if mechanism == "fixed-battery":
        extra = [battery("fixed")]
    elif mechanism == "slider":
        extra = [battery("prismatic")]
    elif mechanism == "arm-on-slider":
        extra = [battery("prismatic")]
        arm_parent = "battery"
    elif mechanism == "pendulum":
        # ASSUMPTION: massless 0.25 m rod, the 2 kg battery as a point bob at its tip
        extra = [Body(name="pendulum", parent="uav", mass=BATTERY_MASS, inertia=0.0, com=(0.25, 0.0),
                      joint=Joint(type="revolute", name="qp", angle=HANG_DOWN))]
    elif mechanism == "dual-arm":
        # ASSUMPTION: two 0.25 m links of 1.0 kg, mounted at joint 1; like the pendulum bob,
        # the counterweight arm carries the battery's 2 kg, so the preset weighs 7.2 kg too
        extra, _ = serial_arm("uav", (0.0, 0.0), (0.25, 0.25), (1.0, 1.0), ("q3", "q4"),
                              link_prefix="cw", limits=False)
    elif mechanism == "wheel":
        # ASSUMPTION: I_RW = 0.01 kg m², massless (its mass lumped into the UAV)
        extra = [battery("fixed"), Body(name="wheel", parent="uav", mass=0.0, inertia=0.01,
                                        joint=Joint(type="revolute", name="qw"))]
    else:
        raise ValueError(f"mechanism: must be one of fixed-battery, slider, pendulum, dual-arm, wheel, arm-on-slider, got {mechanism!r}")
    arm_bodies, ee = serial_arm(arm_parent, arm_origin, **spec)
    # joint order as in the study: the arm first, except where the arm rides on the slider
    bodies = extra + arm_bodies if mechanism == "arm-on-slider" else arm_bodies + extra
    return _model(f"{arm}-{mechanism}", bodies, ee)
