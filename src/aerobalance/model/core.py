"""The planar multibody model: immutable data, validated on construction (docs/design.md).

A model is a kinematic tree rooted at the UAV (the *base*, body 0). Every other body hangs
from a parent through one joint:

* ``revolute``: child frame = parent ∘ T(origin) ∘ R(angle + q)
* ``prismatic``: child frame = parent ∘ T(origin) ∘ R(angle) ∘ T(q, 0)  (slides along its own x)
* ``fixed``: child frame = parent ∘ T(origin) ∘ R(angle)

Angles are counter-clockwise positive, radians; lengths in m, masses in kg, inertias in
kg·m² about the body's own CoG. Algorithms never change a model (Pinocchio's rule): they
are functions of ``(model, q, qd, qdd)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from functools import cached_property
from typing import Any

JOINT_TYPES = ("revolute", "prismatic", "fixed")


class ModelError(ValueError):
    """A model (or scenario) field is out of its allowed range; the message names the field."""


SHOWN_CHARACTERS = 80  # a value longer than this is shown shortened (a 3 MB array is not a message)


def field_error(field_path: str, allowed: str, value: object) -> ModelError:
    """One-line error naming the field, the allowed range and the value given (shortened)."""
    shown = repr(value)
    if len(shown) > SHOWN_CHARACTERS:
        shown = f"{shown[: SHOWN_CHARACTERS - 20]}… ({len(shown)} characters)"
    return ModelError(f"{field_path}: must be {allowed}, got {shown}")


def _finite(path: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise field_error(path, "a number", value)
    if not math.isfinite(value):
        raise field_error(path, "a finite number", value)
    return float(value)


def _nonnegative(path: str, value: object) -> float:
    value = _finite(path, value)
    if value < 0:
        raise field_error(path, ">= 0", value)
    return value


def _vec2(path: str, value: object) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise field_error(path, "a pair [x, y] in m", value)
    return (_finite(f"{path}[0]", value[0]), _finite(f"{path}[1]", value[1]))


def _range(path: str, value: object) -> tuple[float, float] | None:
    if value is None:
        return None
    lo, hi = _vec2(path, value)
    if not lo < hi:
        raise field_error(path, "[low, high] with low < high", value)
    return (lo, hi)


@dataclass(frozen=True)
class Joint:
    """A joint placing a body in its parent's frame.

    Parameters
    ----------
    type : {'revolute', 'prismatic', 'fixed'}
    origin : (float, float)
        Joint position in the parent frame, m.
    angle : float
        Constant rotation α of the child frame, rad (the joint zero, docs/assumptions.md).
    name : str, optional
        Name of the joint coordinate (``q1``, ``qc`` …); required unless fixed.
    position_limits : (float, float), optional
        Allowed joint range, rad or m. Reported in every run, a stop criterion where asked.
    velocity_limit : float, optional
        Allowed |joint speed|, rad/s or m/s.
    """

    type: str = "fixed"
    origin: tuple[float, float] = (0.0, 0.0)
    angle: float = 0.0
    name: str | None = None
    position_limits: tuple[float, float] | None = None
    velocity_limit: float | None = None

    def validated(self, path: str) -> Joint:
        if self.type not in JOINT_TYPES:
            raise field_error(f"{path}.type", f"one of {', '.join(JOINT_TYPES)}", self.type)
        if self.type != "fixed" and not (isinstance(self.name, str) and self.name):
            raise field_error(f"{path}.name", "a non-empty coordinate name for a moving joint", self.name)
        vlim = self.velocity_limit
        if vlim is not None:
            vlim = _finite(f"{path}.velocity_limit", vlim)
            if vlim <= 0:
                raise field_error(f"{path}.velocity_limit", "> 0 (rad/s or m/s)", vlim)
        return replace(
            self,
            origin=_vec2(f"{path}.origin", self.origin),
            angle=_finite(f"{path}.angle", self.angle),
            name=self.name if self.type != "fixed" else None,
            position_limits=_range(f"{path}.position_limits", self.position_limits),
            velocity_limit=vlim,
        )


@dataclass(frozen=True)
class Body:
    """A rigid body of the tree (everything but the UAV).

    Parameters
    ----------
    name : str
    parent : str
        Name of the parent body (``'uav'`` for the base).
    joint : Joint
    mass : float
        kg, ≥ 0.
    inertia : float
        Rotational inertia about the body's CoG, about z, kg·m², ≥ 0.
    com : (float, float)
        CoG in the body frame, m.
    """

    name: str
    parent: str
    joint: Joint = field(default_factory=Joint)
    mass: float = 0.0
    inertia: float = 0.0
    com: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class Point:
    """A named point fixed on a body (end-effector, payload attachment), in the body frame, m."""

    name: str
    body: str
    position: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class Base:
    """The UAV: its CoG is its frame origin. mass in kg, inertia about the CoG in kg·m²."""

    name: str = "uav"
    mass: float = 4.2
    inertia: float = 0.4097


@dataclass(frozen=True)
class Model:
    """A planar kinematic tree rooted at the UAV (docs/design.md).

    Bodies are kept in topological order (a parent before its children), the order in which
    the joint vector ``q_m`` is numbered. Construction validates every field.
    """

    name: str
    base: Base
    bodies: tuple[Body, ...]
    points: tuple[Point, ...] = ()
    gravity: float = 9.81

    def __post_init__(self) -> None:
        base = Base(
            name=self.base.name,
            mass=_positive("model.base.mass", self.base.mass),
            inertia=_positive("model.base.inertia", self.base.inertia),
        )
        object.__setattr__(self, "base", base)
        object.__setattr__(self, "gravity", _nonnegative("model.gravity", self.gravity))
        known = {base.name}
        ordered: list[Body] = []
        pending = list(self.bodies)
        names = [b.name for b in pending]
        for b in pending:
            if names.count(b.name) > 1 or b.name == base.name:
                raise field_error(f"model.bodies.{b.name}", "a unique body name", b.name)
        while pending:
            progress = False
            for b in list(pending):
                if b.parent in known:
                    ordered.append(_validated_body(b))
                    known.add(b.name)
                    pending.remove(b)
                    progress = True
            if not progress:
                b = pending[0]
                raise field_error(
                    f"model.bodies.{b.name}.parent", f"one of {sorted(known | set(names) - {b.name})}", b.parent
                )
        coords = [b.joint.name for b in ordered if b.joint.type != "fixed"]
        for c in coords:
            if coords.count(c) > 1:
                raise field_error("model joint names", "unique joint coordinate names", c)
        pts = []
        for p in self.points:
            if p.body not in known:
                raise field_error(f"model.points.{p.name}.body", f"one of {sorted(known)}", p.body)
            pts.append(replace(p, position=_vec2(f"model.points.{p.name}.position", p.position)))
        object.__setattr__(self, "bodies", tuple(ordered))
        object.__setattr__(self, "points", tuple(pts))

    # kinematics.compiled looks the model up on every call: hash the nested dataclasses once
    # per instance, not per lookup (≈ 25 µs each)
    @cached_property
    def _hash(self) -> int:
        return hash(tuple(getattr(self, f.name) for f in fields(self)))

    def __hash__(self) -> int:
        return self._hash

    def __getstate__(self) -> dict[str, Any]:
        # str hashes are salted per process: a hash pickled into a worker would disagree with
        # the hash of an equal model built there
        state = self.__dict__.copy()
        state.pop("_hash", None)
        return state

    # --- queries ---------------------------------------------------------------------------
    @property
    def n_bodies(self) -> int:
        """Number of bodies, the UAV included."""
        return len(self.bodies) + 1

    # cached: the model is immutable and these are read inside the start solver's residuals
    @cached_property
    def moving_bodies(self) -> tuple[Body, ...]:
        return tuple(b for b in self.bodies if b.joint.type != "fixed")

    @cached_property
    def joint_names(self) -> tuple[str, ...]:
        """Joint coordinate names in ``q_m`` order."""
        # a moving joint always carries its coordinate name (None marks fixed joints only)
        return tuple(b.joint.name for b in self.moving_bodies)  # type: ignore[misc]

    @property
    def n_joints(self) -> int:
        return len(self.joint_names)

    @property
    def total_mass(self) -> float:
        return self.base.mass + sum(b.mass for b in self.bodies)

    def body(self, name: str) -> Body:
        for b in self.bodies:
            if b.name == name:
                return b
        raise field_error("body", f"one of {[b.name for b in self.bodies]}", name)

    def body_index(self, name: str) -> int:
        """Index of a body in the compiled arrays (the UAV is 0)."""
        if name == self.base.name:
            return 0
        for i, b in enumerate(self.bodies):
            if b.name == name:
                return i + 1
        raise field_error("body", f"one of {[self.base.name] + [b.name for b in self.bodies]}", name)

    def joint_index(self, name: str) -> int:
        """Index of a joint coordinate in ``q_m``."""
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise field_error("joint", f"one of {list(self.joint_names)}", name) from None

    def joint_body(self, joint_name: str) -> Body:
        return self.moving_bodies[self.joint_index(joint_name)]

    def point(self, name: str) -> Point:
        for p in self.points:
            if p.name == name:
                return p
        raise field_error("point", f"one of {[p.name for p in self.points]}", name)

    def children(self, name: str) -> tuple[Body, ...]:
        return tuple(b for b in self.bodies if b.parent == name)

    def subtree(self, name: str) -> tuple[str, ...]:
        """Names of ``name`` and all its descendants."""
        out = [name]
        for b in self.bodies:
            if b.parent in out:
                out.append(b.name)
        return tuple(out)

    def rigidly_fixed_to_base(self) -> tuple[str, ...]:
        """Bodies joined to the UAV through fixed joints only."""
        out = [self.base.name]
        for b in self.bodies:
            if b.parent in out and b.joint.type == "fixed":
                out.append(b.name)
        return tuple(out[1:])

    def replace(self, **changes: Any) -> Model:
        return replace(self, **changes)

    def with_body(self, name: str, **changes: Any) -> Model:
        """A copy with one body's fields changed (``joint=...`` replaces the joint)."""
        bodies = tuple(replace(b, **changes) if b.name == name else b for b in self.bodies)
        self.body(name)
        return replace(self, bodies=bodies)


def _positive(path: str, value: object) -> float:
    value = _finite(path, value)
    if value <= 0:
        raise field_error(path, "> 0", value)
    return value


def _validated_body(b: Body) -> Body:
    path = f"model.bodies.{b.name}"
    if not isinstance(b.joint, Joint):
        raise field_error(f"{path}.joint", "a Joint", b.joint)
    return replace(
        b,
        joint=b.joint.validated(f"{path}.joint"),
        mass=_nonnegative(f"{path}.mass", b.mass),
        inertia=_nonnegative(f"{path}.inertia", b.inertia),
        com=_vec2(f"{path}.com", b.com),
    )
