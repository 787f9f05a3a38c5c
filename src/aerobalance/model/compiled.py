"""A model compiled to flat arrays, the form every compiled algorithm works on (docs/conventions.md)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .core import Model

FIXED, REVOLUTE, PRISMATIC = 0, 1, 2
_JOINT_CODE = {"fixed": FIXED, "revolute": REVOLUTE, "prismatic": PRISMATIC}


class CompiledModel(NamedTuple):
    """Flat arrays of a model; index 0 is the UAV. Lengths m, masses kg, inertias kg·m²."""

    parent: np.ndarray  # int64[nb], -1 for the UAV
    jtype: np.ndarray  # int64[nb], FIXED / REVOLUTE / PRISMATIC
    qidx: np.ndarray  # int64[nb], index in q_m, -1 where fixed
    origin: np.ndarray  # float64[nb, 2], joint position in the parent frame
    alpha: np.ndarray  # float64[nb], constant joint angle
    mass: np.ndarray  # float64[nb]
    inertia: np.ndarray  # float64[nb], about the CoG
    com: np.ndarray  # float64[nb, 2], CoG in the body frame
    gravity: float  # m/s², acting along -y
    n_joints: int


def compile_model(model: Model) -> CompiledModel:
    """Flatten a model into arrays (bodies in topological order, UAV first)."""
    nb = model.n_bodies
    names = [model.base.name] + [b.name for b in model.bodies]
    parent = np.full(nb, -1, np.int64)
    jtype = np.zeros(nb, np.int64)
    qidx = np.full(nb, -1, np.int64)
    origin = np.zeros((nb, 2))
    alpha = np.zeros(nb)
    mass = np.zeros(nb)
    inertia = np.zeros(nb)
    com = np.zeros((nb, 2))
    mass[0], inertia[0] = model.base.mass, model.base.inertia
    k = 0
    for i, b in enumerate(model.bodies, start=1):
        parent[i] = names.index(b.parent)
        jtype[i] = _JOINT_CODE[b.joint.type]
        if jtype[i] != FIXED:
            qidx[i] = k
            k += 1
        origin[i] = b.joint.origin
        alpha[i] = b.joint.angle
        mass[i], inertia[i], com[i] = b.mass, b.inertia, b.com
    return CompiledModel(parent, jtype, qidx, origin, alpha, mass, inertia, com, float(model.gravity), int(k))


def body_mask(model: Model, names) -> np.ndarray:
    """int64[nb] mask of the named bodies (the UAV is ``model.base.name``)."""
    mask = np.zeros(model.n_bodies, np.int64)
    for n in names:
        mask[model.body_index(n)] = 1
    return mask
