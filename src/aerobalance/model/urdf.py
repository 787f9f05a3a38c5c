"""A planar model from a robot description (URDF): the arm's links, joints, limits and inertias
in one plane of the robot, mounted on the UAV (docs/ecosystem.md, "URDF import").

The plane is two of the URDF's axes, ``ab``: the model's x is the URDF's a, its y the URDF's b,
and the plane's normal n = a × b is the model's z (angles counter-clockwise about it). A robot is
planar in that plane when every joint origin turns only about n, every revolute (or continuous)
joint turns about ±n and every prismatic joint slides in the plane; anything else (a revolute
axis in the plane, a prismatic axis off it, a floating or planar joint, a tilted frame) is
refused with one line naming the joint. Offsets along n are dropped (they do not change planar
motion). A joint about −n becomes a model joint about +n of the negated coordinate (its limits
negated and swapped).

Inertias are projected: a link's planar inertia is nᵀ R I Rᵀ n about its CoG (R the inertial
frame's rotation), its CoG the in-plane part of the inertial origin. Fixed joints are merged:
the child's mass joins its parent's (CoGs combined, inertias moved by the parallel-axis
theorem), its frame origin becomes a named point of the parent (the EE of an arm that ends in a
``tool`` link), and its children hang from the parent. The URDF's root link is the mount on the
UAV: with mass it is a fixed body of the model, without it its joints attach to the UAV directly.

Read with the standard library's XML parser: of the URDF parsers on PyPI, yourdfpy brings
trimesh and lxml for meshes that a planar model never uses, and urdf-parser-py has not been
released since 2021; the part of the format read here is a few elements and attributes.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .core import ModelError
from .io import model_from_dict
from .presets import merged, part_table

AXES = {"x": 0, "y": 1, "z": 2}
TOLERANCE = 1e-9  # of a unit vector's off-plane part, of a rotation's tilt out of the plane


class NotPlanar(ModelError):
    """The robot description cannot be written as a planar model (one line: which element, why)."""


def rotation(rpy) -> np.ndarray:
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _floats(text: str | None, n: int, default: float = 0.0) -> list[float]:
    if text is None:
        return [default] * n
    values = [float(v) for v in text.split()]
    if len(values) != n:
        raise ModelError(f"URDF: {n} numbers expected, got {text!r}")
    return values


@dataclass
class Plane:
    """The plane ``ab`` of the URDF: in-plane axes a, b and the normal n = a × b."""

    a: np.ndarray
    b: np.ndarray
    n: np.ndarray

    @classmethod
    def named(cls, name: str) -> Plane:
        if len(name) != 2 or name[0] not in AXES or name[1] not in AXES or name[0] == name[1]:
            raise ModelError(f"--plane: two different axes of x, y, z (xy, xz, yz, …), got {name!r}")
        a, b = np.eye(3)[AXES[name[0]]], np.eye(3)[AXES[name[1]]]
        return cls(a, b, np.cross(a, b))

    def project(self, v) -> tuple[float, float]:
        v = np.asarray(v, float)
        return float(v @ self.a), float(v @ self.b)

    def turn(self, what: str, rot: np.ndarray) -> float:
        """The angle about n of a rotation that must turn about n only (else :class:`NotPlanar`)."""
        if np.abs(rot @ self.n - self.n).max() > TOLERANCE:
            raise NotPlanar(f"{what}: its frame tilts out of the plane (it turns about an axis other than the normal)")
        ra = rot @ self.a
        return math.atan2(float(ra @ self.b), float(ra @ self.a))


@dataclass
class Link:
    """A link's planar mass properties in its own URDF frame: mass, CoG (in-plane), inertia
    about the CoG about n, and the named points (merged links' origins)."""

    mass: float = 0.0
    com: tuple[float, float] = (0.0, 0.0)
    inertia: float = 0.0
    points: dict[str, tuple[float, float]] = field(default_factory=dict)

    def absorb(self, other: Link, origin: tuple[float, float], angle: float) -> None:
        """Merge ``other``, whose frame sits at ``origin`` turned by ``angle`` in this frame."""
        c, s = math.cos(angle), math.sin(angle)

        def here(p):
            return (origin[0] + c * p[0] - s * p[1], origin[1] + s * p[0] + c * p[1])

        for name, p in other.points.items():
            self.points[name] = here(p)
        if other.mass == 0.0 and other.inertia == 0.0:
            return
        oc = here(other.com)
        total = self.mass + other.mass
        com = (
            (
                (self.mass * self.com[0] + other.mass * oc[0]) / total,
                (self.mass * self.com[1] + other.mass * oc[1]) / total,
            )
            if total > 0
            else self.com
        )

        def moved(m, p):
            return m * ((p[0] - com[0]) ** 2 + (p[1] - com[1]) ** 2)

        self.inertia = self.inertia + moved(self.mass, self.com) + other.inertia + moved(other.mass, oc)
        self.mass, self.com = total, com


def _link(element, plane: Plane) -> Link:
    inertial = element.find("inertial")
    if inertial is None:
        return Link()
    origin = inertial.find("origin")
    xyz = _floats(origin.get("xyz") if origin is not None else None, 3)
    rot = rotation(_floats(origin.get("rpy") if origin is not None else None, 3))
    mass_el, inertia_el = inertial.find("mass"), inertial.find("inertia")
    mass = float(mass_el.get("value", 0.0)) if mass_el is not None else 0.0
    inertia = 0.0
    if inertia_el is not None:
        i = {k: float(inertia_el.get(k, 0.0)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        tensor = np.array(
            [[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]], [i["ixz"], i["iyz"], i["izz"]]]
        )
        n = rot.T @ plane.n  # the normal in the inertial frame
        inertia = float(n @ tensor @ n)
    return Link(mass, plane.project(xyz), inertia)


@dataclass
class _Joint:
    name: str
    type: str
    parent: str
    child: str
    origin: tuple[float, float]
    angle: float
    sign: float = 1.0  # −1: about −n, the model's coordinate is the URDF's negated
    slide: float = 0.0  # prismatic: the axis' angle in the joint frame
    limits: tuple[float, float] | None = None
    velocity: float | None = None


def _joint(element, plane: Plane) -> _Joint:
    name, kind = element.get("name", "?"), element.get("type", "?")
    what = f"joint {name!r} ({kind})"
    if kind not in ("revolute", "continuous", "prismatic", "fixed"):
        raise NotPlanar(f"{what}: only revolute, continuous, prismatic and fixed joints can be planar")
    origin = element.find("origin")
    xyz = _floats(origin.get("xyz") if origin is not None else None, 3)
    angle = plane.turn(what, rotation(_floats(origin.get("rpy") if origin is not None else None, 3)))
    j = _Joint(
        name, kind, element.find("parent").get("link"), element.find("child").get("link"), plane.project(xyz), angle
    )
    if kind == "fixed":
        return j
    axis_el = element.find("axis")  # URDF's default axis: x
    axis = np.array(_floats(axis_el.get("xyz"), 3)) if axis_el is not None and axis_el.get("xyz") else np.eye(3)[0]
    if not np.linalg.norm(axis) > 0:
        raise ModelError(f"URDF: {what}: a zero axis")
    axis = axis / np.linalg.norm(axis)
    along = float(axis @ plane.n)
    if kind == "prismatic":
        if abs(along) > TOLERANCE:
            raise NotPlanar(f"{what}: its axis {axis.tolist()} leaves the plane (a prismatic axis must lie in it)")
        j.slide = math.atan2(*reversed(plane.project(axis)))
    elif abs(abs(along) - 1.0) > TOLERANCE:
        raise NotPlanar(f"{what}: its axis {axis.tolist()} is not the plane's normal {plane.n.tolist()}")
    else:
        j.sign = math.copysign(1.0, along)
    limit = element.find("limit")
    if limit is not None:
        if kind != "continuous" and ("lower" in limit.attrib or "upper" in limit.attrib):
            lo, hi = float(limit.get("lower", 0.0)), float(limit.get("upper", 0.0))
            j.limits = (lo, hi) if j.sign > 0 else (-hi, -lo)
        if float(limit.get("velocity", 0.0)) > 0:
            j.velocity = float(limit.get("velocity"))
    return j


def planar_arm(urdf: str | Path, plane: str = "xz", mount=(0.0, 0.0, 0.0), parent: str = "uav") -> dict:
    """The ``bodies`` and ``points`` tables of the robot in the file ``urdf``, in
    ``plane``, its root link fixed to body ``parent`` at ``mount`` = (x, y, angle) (m, m, rad).

    Raises :class:`NotPlanar` (one line) for what cannot be planar.
    """
    try:
        robot = ET.parse(urdf).getroot()
    except ET.ParseError as exc:
        raise ModelError(f"{urdf}: not XML ({exc})") from None
    if robot.tag != "robot":
        raise ModelError(f"URDF: the root element must be <robot>, got <{robot.tag}>")
    pl = Plane.named(plane)
    links = {el.get("name"): _link(el, pl) for el in robot.findall("link")}
    joints = [_joint(el, pl) for el in robot.findall("joint")]
    children = {j.child for j in joints}
    roots = [name for name in links if name not in children]
    if len(roots) != 1:
        raise ModelError(f"URDF: one root link expected, got {roots}")
    parent_of = {j.child: j.parent for j in joints}

    def depth(link: str) -> int:
        return 0 if link not in parent_of else 1 + depth(parent_of[link])

    # fixed joints merged from the leaves up: each child into its parent, its joints moved up
    kept = [j for j in joints if j.type != "fixed"]
    for j in sorted((j for j in joints if j.type == "fixed"), key=lambda j: -depth(j.child)):
        links[j.parent].absorb(links.pop(j.child), j.origin, j.angle)
        links[j.parent].points.setdefault(j.child, j.origin)
        c, s = math.cos(j.angle), math.sin(j.angle)
        for k in kept:
            if k.parent == j.child:
                k.parent = j.parent
                k.origin = (
                    j.origin[0] + c * k.origin[0] - s * k.origin[1],
                    j.origin[1] + s * k.origin[0] + c * k.origin[1],
                )
                k.angle = j.angle + k.angle
    root = roots[0]
    bodies: dict[str, dict] = {}
    points: dict[str, dict] = {}
    # the model frame of a link: its URDF frame turned by `slide` (a prismatic axis becomes body x)
    turn = {root: 0.0}

    def local(link: str, p) -> list[float]:
        c, s = math.cos(-turn[link]), math.sin(-turn[link])
        return [c * p[0] - s * p[1], s * p[0] + c * p[1]]

    def place(link: str, body: str) -> None:
        for name, p in links[link].points.items():
            points[name] = {"body": body, "position": local(link, p)}

    mounted = links[root].mass > 0 or links[root].inertia > 0
    if mounted:
        bodies[root] = {
            "parent": parent,
            "mass": links[root].mass,
            "inertia": links[root].inertia,
            "com": list(links[root].com),
            "joint": {"type": "fixed", "origin": [mount[0], mount[1]], "angle": mount[2]},
        }
        place(root, root)
    elif links[root].points:
        raise ModelError(f"URDF: the massless root link {root!r} carries points; give it a mass or move them")

    def attach(link: str) -> None:
        for j in [k for k in kept if k.parent == link]:
            turn[j.child] = j.slide
            if link == root and not mounted:  # the root's joints hang from the UAV at the mount
                c, s = math.cos(mount[2]), math.sin(mount[2])
                origin = [mount[0] + c * j.origin[0] - s * j.origin[1], mount[1] + s * j.origin[0] + c * j.origin[1]]
                body_parent, angle = parent, mount[2] + j.angle + j.slide
            else:
                origin, body_parent, angle = local(link, j.origin), link, j.angle - turn[link] + j.slide
            joint = {"type": "prismatic" if j.type == "prismatic" else "revolute", "name": j.name}
            joint |= {"origin": origin, "angle": angle}
            if j.limits is not None:
                joint["position_limits"] = list(j.limits)
            if j.velocity is not None:
                joint["velocity_limit"] = j.velocity
            body = links[j.child]
            bodies[j.child] = {
                "parent": body_parent,
                "mass": body.mass,
                "inertia": body.inertia,
                "com": local(j.child, body.com),
                "joint": joint,
            }
            place(j.child, j.child)
            attach(j.child)

    attach(root)
    return {"bodies": bodies, "points": points}


def planar_model(urdf, plane="xz", mount=(0.0, 0.0, 0.0), uav: str = "uav", add=(), name: str | None = None):
    """The model table of a UAM: the catalogue part ``uav``, the arm from ``urdf``
    (:func:`planar_arm`), then the catalogue parts ``add`` (e.g. ``battery-fixed``), validated."""
    table = merged({"name": name or "urdf"}, part_table(uav))
    table = merged(table, planar_arm(urdf, plane, mount, parent=table["base"]["name"]))
    for part in add:
        table = merged(table, part_table(part))
    model_from_dict(table)  # one-line errors now, not when the file is run
    return table
