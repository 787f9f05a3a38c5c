"""Model <-> plain dict (the TOML ``[model]`` table), with strict key checking (docs/design.md)."""

from __future__ import annotations

import dataclasses
import math

from .core import Base, Body, Joint, Model, Point, field_error

_MODEL_KEYS = {"name", "base", "bodies", "points", "gravity"}
_BASE_KEYS = {"name", "mass", "inertia"}
_BODY_KEYS = {"parent", "joint", "mass", "inertia", "com"}
_JOINT_KEYS = {"type", "origin", "angle", "name", "position_limits", "velocity_limit"}
_POINT_KEYS = {"body", "position"}


def check_keys(path: str, table, allowed, what: str = "a known key") -> None:
    """Raise a one-line error for a non-table or for the first unknown key."""
    if not isinstance(table, dict):
        raise field_error(path, "a table", table)
    for key in table:
        if key not in allowed:
            raise field_error(f"{path}.{key}", f"{what} ({', '.join(sorted(allowed)) or 'none'})", key)


def dataclass_from_dict(cls, d, path: str, what: str = "a known key", skip=()):
    """A frozen dataclass from its TOML table: one-line errors for a non-table, an unknown key
    (naming ``path.key``) or a missing field; arrays become tuples. ``skip`` keys are not fields."""
    check_keys(path, d, {f.name for f in dataclasses.fields(cls)} | set(skip), what)
    try:
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in d.items() if k not in skip})
    except TypeError as exc:
        raise field_error(path, "a complete table", str(exc)) from None


def dataclass_to_dict(obj, **first) -> dict:
    """The TOML table of a dataclass (tuples as arrays), after the ``first`` entries."""
    d = dict(first)
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        d[f.name] = list(v) if isinstance(v, tuple) else v
    return d


def model_from_dict(d: dict, path: str = "model") -> Model:
    """Build a validated :class:`Model` from its TOML table."""
    check_keys(path, d, _MODEL_KEYS)
    base_d = d.get("base", {})
    check_keys(f"{path}.base", base_d, _BASE_KEYS)
    bodies = []
    bodies_d = d.get("bodies", {})
    check_keys(f"{path}.bodies", bodies_d, set(bodies_d) if isinstance(bodies_d, dict) else set())
    for name, bd in bodies_d.items():
        check_keys(f"{path}.bodies.{name}", bd, _BODY_KEYS)
        if "parent" not in bd:
            raise field_error(f"{path}.bodies.{name}.parent", "the name of a parent body", None)
        jd = bd.get("joint", {})
        check_keys(f"{path}.bodies.{name}.joint", jd, _JOINT_KEYS)
        joint = Joint(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in jd.items()})
        bodies.append(
            Body(
                name=name,
                parent=bd["parent"],
                joint=joint,
                mass=bd.get("mass", 0.0),
                inertia=bd.get("inertia", 0.0),
                com=tuple(bd.get("com", (0.0, 0.0))),
            )
        )
    points = []
    points_d = d.get("points", {})
    for name, pd in points_d.items():
        check_keys(f"{path}.points.{name}", pd, _POINT_KEYS)
        if "body" not in pd:
            raise field_error(f"{path}.points.{name}.body", "the name of a body", None)
        points.append(Point(name=name, body=pd["body"], position=tuple(pd.get("position", (0.0, 0.0)))))
    return Model(
        name=d.get("name", "model"),
        base=Base(**base_d),
        bodies=tuple(bodies),
        points=tuple(points),
        gravity=d.get("gravity", 9.81),
    )


def model_to_dict(model: Model) -> dict:
    """The model's TOML table (round trips through :func:`model_from_dict`)."""
    bodies = {}
    for b in model.bodies:
        j = {"type": b.joint.type, "origin": list(b.joint.origin), "angle": b.joint.angle}
        if b.joint.name is not None:
            j["name"] = b.joint.name
        if b.joint.position_limits is not None:
            j["position_limits"] = list(b.joint.position_limits)
        if b.joint.velocity_limit is not None:
            j["velocity_limit"] = b.joint.velocity_limit
        bodies[b.name] = {"parent": b.parent, "mass": b.mass, "inertia": b.inertia, "com": list(b.com), "joint": j}
    return {
        "name": model.name,
        "gravity": model.gravity,
        "base": {"name": model.base.name, "mass": model.base.mass, "inertia": model.base.inertia},
        "bodies": bodies,
        "points": {p.name: {"body": p.body, "position": list(p.position)} for p in model.points},
    }


def model_description(model: Model) -> dict:
    """The ``model.json`` document: every body with its placement and the conventions."""
    d = model_to_dict(model)
    d["conventions"] = {
        "frame": "world x right, y up, z out of the plane; gravity (0, -g)",
        "angles": "counter-clockwise positive, radians",
        "revolute": "child frame = parent * T(origin) * R(angle + q); axis z",
        "prismatic": "child frame = parent * T(origin) * R(angle) * T(q, 0); axis = child x",
        "fixed": "child frame = parent * T(origin) * R(angle)",
        "inertia": "kg m^2 about the body's CoG; com in the body frame, m",
        "base": "the UAV; its CoG is its frame origin; roll = its angle",
        "joint_order": list(model.joint_names),
        "joint_zero_degrees": {b.joint.name: math.degrees(b.joint.angle) for b in model.moving_bodies},
    }
    d["total_mass"] = model.total_mass
    return d
