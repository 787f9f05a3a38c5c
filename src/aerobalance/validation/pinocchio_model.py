"""The same planar tree as a Pinocchio model (docs/validation.md; issue 8).

Mapping (docs/design.md):

* planar base = three chained joints at the world origin with identity placements: PX, PY
  (massless intermediate bodies) and RZ carrying the UAV. A PX/PY joint's axis is its parent's
  x/y, here the world's, so ``q[:3] = (x_B, y_B, φ)`` and ``v[:3] = (ẋ_B, ẏ_B, ω)`` in world
  axes, with φ a rotation about the UAV CoG: Pinocchio's ``q`` and ``v`` are our ``q`` and ``qd``
  in the same units, at most reordered. Pinocchio needs each subtree's dofs contiguous, so joints
  are added depth first (children in model order, as MuJoCo numbers them); ``idx`` maps our order
  to Pinocchio's and is the identity for models listed depth first (every preset);
* revolute = RZ, joint placement T(o) ∘ R(α) in the parent body's frame; prismatic = PX with the
  same placement, so it slides along the child's rotated x axis (T(o) ∘ R(α) ∘ T(q, 0));
* a fixed body is merged into the joint that carries its parent: its inertia is appended there
  at its placement, and it keeps a BODY frame of its own;
* named points are OP_FRAMEs; gravity (0, −g, 0).

Inertia tensors are diag(I, I, I) about the CoG, as in the MJCF: only I_zz enters planar motion.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..model.core import Model


class PinocchioModel(NamedTuple):
    """A ``pin.Model`` with the frame ids of our bodies and points and our coordinate order.

    Attributes
    ----------
    model : pin.Model
    body_frames : dict of str to int
        BODY frame id of every body, the UAV included.
    point_frames : dict of str to int
        OP_FRAME id of every named point.
    idx : int array (3 + n_joints,)
        Pinocchio's index of each of our coordinates: ``q_pin[idx] = q``, ``v_pin[idx] = qd``.
        The identity when the model lists its bodies depth first.
    """

    model: pin.Model
    body_frames: dict[str, int]
    point_frames: dict[str, int]
    idx: np.ndarray


def _placement(origin, angle: float) -> pin.SE3:
    """T(origin) ∘ R_z(angle): origin in m, angle in rad."""
    return pin.SE3(pin.utils.rotate("z", angle), np.array([origin[0], origin[1], 0.0]))


def _inertia(mass: float, inertia: float, com) -> pin.Inertia:
    """Spatial inertia in the body frame: mass kg, inertia kg·m² about the CoG, com in m."""
    return pin.Inertia(float(mass), np.array([com[0], com[1], 0.0]), inertia * np.eye(3))


def to_pinocchio(model: Model) -> PinocchioModel:
    """Build the Pinocchio model of a planar tree.

    Parameters
    ----------
    model : Model

    Returns
    -------
    PinocchioModel
        ``(model, body_frames, point_frames, idx)``: the ``pin.Model`` (``nq = nv = 3 + n_joints``,
        our coordinates and units), dicts from body names (the UAV included) and point names
        to frame ids, and ``idx`` with ``q_pin[idx] = q``, ``v_pin[idx] = qd``.
    """
    b = model.base.name
    base_names = (f"{b}_x", f"{b}_y", f"{b}_roll")
    if set(base_names) & set(model.joint_names):
        raise ValueError(
            f"joint names: the base coordinates are named {base_names}; a model joint "
            f"may not reuse them, got {list(model.joint_names)}"
        )
    pm = pin.Model()
    pm.name = model.name
    pm.gravity = pin.Motion(np.array([0.0, -model.gravity, 0.0]), np.zeros(3))
    eye = pin.SE3.Identity()
    jx = pm.addJoint(0, pin.JointModelPX(), eye, base_names[0])
    jy = pm.addJoint(jx, pin.JointModelPY(), eye, base_names[1])
    jr = pm.addJoint(jy, pin.JointModelRZ(), eye, base_names[2])
    pm.appendBodyToJoint(jr, _inertia(model.base.mass, model.base.inertia, (0.0, 0.0)), eye)
    # each body: (joint carrying it, its frame's placement in that joint's frame, frame id)
    where = {b: (jr, eye, pm.addBodyFrame(b, jr, eye, 0))}
    # Pinocchio needs every subtree's dofs contiguous: add the bodies depth first
    stack = list(reversed(model.children(b)))
    while stack:
        body = stack.pop()
        stack.extend(reversed(model.children(body.name)))
        pj, pplace, pframe = where[body.parent]
        place = pplace * _placement(body.joint.origin, body.joint.angle)
        inertia = _inertia(body.mass, body.inertia, body.com)
        if body.joint.type == "fixed":
            pm.appendBodyToJoint(pj, inertia, place)
            where[body.name] = (pj, place, pm.addBodyFrame(body.name, pj, place, pframe))
            continue
        jmodel = pin.JointModelRZ() if body.joint.type == "revolute" else pin.JointModelPX()
        jid = pm.addJoint(pj, jmodel, place, body.joint.name)
        pm.appendBodyToJoint(jid, inertia, eye)
        where[body.name] = (jid, eye, pm.addBodyFrame(body.name, jid, eye, pframe))
    points = {}
    for p in model.points:
        jid, place, frame = where[p.body]
        local = place * pin.SE3(np.eye(3), np.array([p.position[0], p.position[1], 0.0]))
        # append_inertia=False: a point adds no mass
        points[p.name] = pm.addFrame(pin.Frame(p.name, jid, frame, local, pin.FrameType.OP_FRAME), False)
    joints = [pm.getJointId(n) for n in base_names + model.joint_names]
    idx = np.array([pm.idx_qs[j] for j in joints], dtype=np.int64)
    assert np.array_equal(idx, [pm.idx_vs[j] for j in joints])  # one dof per joint
    return PinocchioModel(pm, {k: v[2] for k, v in where.items()}, points, idx)
