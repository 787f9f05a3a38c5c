"""Kinematics and momentum of the planar tree (study §2.2, eqs 2.2.5–2.2.9; docs/equations.md,
"Kinematics and momentum").

Two layers, one implementation: compiled kernels (``*_k``, numba, on the arrays of
:class:`~aerobalance.model.compiled.CompiledModel`, writing into caller buffers, no
allocation) that the simulation loop calls every step, and thin Python functions of
``(model, q, qd)`` on top of them (Pinocchio style) for users and tests.

Conventions: ``q = (x_B, y_B, φ, q_m…)`` (m, m, rad, joint units), ``qd`` likewise with
``v_b = (ẋ_B, ẏ_B, ω)`` in world axes. The angular momentum is taken about the UAV CoG r_B.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .jit import no_alloc
from .model.compiled import PRISMATIC, REVOLUTE, CompiledModel, compile_model
from .model.core import Model

# --------------------------------------------------------------------------------------
# compiled kernels
# --------------------------------------------------------------------------------------


@no_alloc
def frames_k(cm, qb, qm, theta, cs, p, c):
    """Body angles θ_i (rad) with (cos θ_i, sin θ_i) in ``cs``, joint-frame origins p_i and CoGs
    c_i (world, m). One cosine/sine pair per revolute joint (and per angled fixed/prismatic
    joint): the trigonometry is most of a step's cost."""
    theta[0] = qb[2]
    cs[0, 0], cs[0, 1] = math.cos(qb[2]), math.sin(qb[2])
    p[0, 0], p[0, 1] = qb[0], qb[1]
    for i in range(1, cm.parent.shape[0]):
        par = cm.parent[i]
        ct, st = cs[par, 0], cs[par, 1]
        ox, oy = cm.origin[i, 0], cm.origin[i, 1]
        px = p[par, 0] + ct * ox - st * oy
        py = p[par, 1] + st * ox + ct * oy
        th = theta[par] + cm.alpha[i]
        if cm.jtype[i] == REVOLUTE:
            th += qm[cm.qidx[i]]
        if cm.jtype[i] == REVOLUTE or cm.alpha[i] != 0.0:
            ct, st = math.cos(th), math.sin(th)
        if cm.jtype[i] == PRISMATIC:
            s = qm[cm.qidx[i]]
            px += ct * s
            py += st * s
        theta[i] = th
        cs[i, 0], cs[i, 1] = ct, st
        p[i, 0], p[i, 1] = px, py
    for i in range(cm.parent.shape[0]):
        ct, st = cs[i, 0], cs[i, 1]
        c[i, 0] = p[i, 0] + ct * cm.com[i, 0] - st * cm.com[i, 1]
        c[i, 1] = p[i, 1] + st * cm.com[i, 0] + ct * cm.com[i, 1]


@no_alloc
def body_point_k(cs, p, body, local, out):
    """World position of a point given in a body's frame (``cs`` from :func:`frames_k`)."""
    ct, st = cs[body, 0], cs[body, 1]
    out[0] = p[body, 0] + ct * local[0] - st * local[1]
    out[1] = p[body, 1] + st * local[0] + ct * local[1]


@no_alloc
def point_jacobian_k(cm, cs, p, body, rx, ry, J, slot):
    """J[slot] (2 × n) = ∂r/∂q_m of world point (rx, ry) fixed on ``body`` (docs/equations.md,
    "Kinematics and momentum").

    Walks up the body's chain: a revolute joint at p_j gives S(r − p_j), a prismatic one its
    slide axis. ``J`` is 3-D so a body's slot is written in place (no array view per call).
    """
    for k in range(J.shape[2]):
        J[slot, 0, k] = 0.0
        J[slot, 1, k] = 0.0
    j = body
    while j > 0:
        k = cm.qidx[j]
        if k >= 0:
            if cm.jtype[j] == REVOLUTE:
                J[slot, 0, k] = -(ry - p[j, 1])
                J[slot, 1, k] = rx - p[j, 0]
            else:
                J[slot, 0, k] = cs[j, 0]
                J[slot, 1, k] = cs[j, 1]
        j = cm.parent[j]


@no_alloc
def cog_jacobians_k(cm, cs, p, c, Jc, Jt):
    """CoG Jacobians Jc[i] (2 × n) and angle Jacobians Jt[i] (n) w.r.t. q_m of every body."""
    for i in range(cm.parent.shape[0]):
        point_jacobian_k(cm, cs, p, i, c[i, 0], c[i, 1], Jc, i)
        for k in range(Jt.shape[1]):
            Jt[i, k] = 0.0
        j = i
        while j > 0:
            if cm.jtype[j] == REVOLUTE:
                Jt[i, cm.qidx[j]] = 1.0
            j = cm.parent[j]


@no_alloc
def momentum_matrix_k(cm, mask, rb, c, Jc, Jt, Hb, Hm):
    """Momentum matrix of the bodies in ``mask`` about r_B: L_S = Hb v_b + Hm q̇_m (study eq. 2.2.6).

    Hb = [[M, 0, −M d_y], [0, M, M d_x], [−M d_y, M d_x, I_B]] with M, d, I_B of the set;
    Hm columns: Σ m_i ∂c_i/∂q and Σ [I_i ∂θ_i/∂q + m_i (c_i − r_B) × ∂c_i/∂q].
    """
    n = Hm.shape[1]
    msum = 0.0
    mdx = 0.0
    mdy = 0.0
    ib = 0.0
    for k in range(n):  # explicit loops and locals: ≈ 15 % faster than slices here (every step)
        Hm[0, k] = 0.0
        Hm[1, k] = 0.0
        Hm[2, k] = 0.0
    for i in range(cm.parent.shape[0]):
        if mask[i] == 0:
            continue
        m = cm.mass[i]
        inertia = cm.inertia[i]
        dx = c[i, 0] - rb[0]
        dy = c[i, 1] - rb[1]
        msum += m
        mdx += m * dx
        mdy += m * dy
        ib += inertia + m * (dx * dx + dy * dy)
        for k in range(n):
            jx = Jc[i, 0, k]
            jy = Jc[i, 1, k]
            Hm[0, k] += m * jx
            Hm[1, k] += m * jy
            Hm[2, k] += inertia * Jt[i, k] + m * (dx * jy - dy * jx)
    Hb[0, 0] = msum
    Hb[0, 1] = 0.0
    Hb[0, 2] = -mdy
    Hb[1, 0] = 0.0
    Hb[1, 1] = msum
    Hb[1, 2] = mdx
    Hb[2, 0] = -mdy
    Hb[2, 1] = mdx
    Hb[2, 2] = ib
    return msum


@no_alloc
def set_cog_k(cm, mask, c, rb, out):
    """Mass of the bodies in ``mask`` (kg), returned, and their CoG relative to r_B (world axes,
    m) into ``out`` (study eq. 2.2.1); ``out`` is left as it is for a massless set."""
    msum = 0.0
    sx = 0.0
    sy = 0.0
    for i in range(mask.shape[0]):
        if mask[i] != 0:
            m = cm.mass[i]
            msum += m
            sx += m * (c[i, 0] - rb[0])
            sy += m * (c[i, 1] - rb[1])
    if msum > 0:
        out[0] = sx / msum
        out[1] = sy / msum
    return msum


@no_alloc
def inv3_k(A, out):
    """out = A⁻¹ for a 3 × 3 A (adjugate over determinant); returns the determinant."""
    a00, a01, a02 = A[0, 0], A[0, 1], A[0, 2]
    a10, a11, a12 = A[1, 0], A[1, 1], A[1, 2]
    a20, a21, a22 = A[2, 0], A[2, 1], A[2, 2]
    c00 = a11 * a22 - a12 * a21
    c01 = a12 * a20 - a10 * a22
    c02 = a10 * a21 - a11 * a20
    det = a00 * c00 + a01 * c01 + a02 * c02
    if det == 0.0:  # singular: the caller reads the determinant (never divide by zero in the loop)
        return det
    inv = 1.0 / det
    out[0, 0] = c00 * inv
    out[0, 1] = (a02 * a21 - a01 * a22) * inv
    out[0, 2] = (a01 * a12 - a02 * a11) * inv
    out[1, 0] = c01 * inv
    out[1, 1] = (a00 * a22 - a02 * a20) * inv
    out[1, 2] = (a02 * a10 - a00 * a12) * inv
    out[2, 0] = c02 * inv
    out[2, 1] = (a01 * a20 - a00 * a21) * inv
    out[2, 2] = (a00 * a11 - a01 * a10) * inv
    return det


# --------------------------------------------------------------------------------------
# Python API: functions of (model, q, qd)
# --------------------------------------------------------------------------------------


@lru_cache(maxsize=64)
def compiled(model: Model) -> CompiledModel:
    """The model's flat arrays, compiled once per model."""
    return compile_model(model)


def _split(model: Model, q):
    q = np.ascontiguousarray(q, dtype=float)  # frames_k only reads the two views: no copies
    if q.shape != (3 + model.n_joints,):
        raise ValueError(f"q: must have length 3 + n_joints = {3 + model.n_joints}, got shape {q.shape}")
    return q[:3], q[3:]


def _frames(model: Model, q):
    """(θ, cs, p, c) as :func:`frames_k` writes them."""
    cm = compiled(model)
    qb, qm = _split(model, q)
    nb = model.n_bodies
    theta, cs, p, c = np.zeros(nb), np.zeros((nb, 2)), np.zeros((nb, 2)), np.zeros((nb, 2))
    frames_k(cm, qb, qm, theta, cs, p, c)
    return theta, cs, p, c


def frames(model: Model, q):
    """(θ, p, c): body angles (rad), joint-frame origins and CoGs (world, m), UAV first."""
    theta, _, p, c = _frames(model, q)
    return theta, p, c


def point_position(model: Model, q, body: str, local=(0.0, 0.0)) -> np.ndarray:
    """World position (m) of a point given in ``body``'s frame."""
    _, cs, p, _ = _frames(model, q)  # frames_k's cos/sin: body_point would recompute them
    out = np.zeros(2)
    body_point_k(cs, p, model.body_index(body), np.asarray(local, float), out)
    return out


def body_point(theta, p, body: int, local) -> np.ndarray:
    """World position (m) of a point given in the frame of body index ``body``, from :func:`frames`."""
    cs = np.column_stack([np.cos(theta), np.sin(theta)])
    out = np.zeros(2)
    body_point_k(cs, p, body, np.asarray(local, float), out)
    return out


def point_jacobian(model: Model, q, body: str, local=(0.0, 0.0)) -> np.ndarray:
    """Full Jacobian (2 × (3+n)) [J_b | J_m] of a body point: ṙ = J q̇ (docs/equations.md, "Kinematics and momentum")."""
    cm = compiled(model)
    theta, cs, p, _ = _frames(model, q)
    bi = model.body_index(body)
    r = np.zeros(2)
    body_point_k(cs, p, bi, np.asarray(local, float), r)
    J = np.zeros((2, 3 + model.n_joints))
    J[0, 0] = J[1, 1] = 1.0
    J[0, 2] = -(r[1] - q[1])
    J[1, 2] = r[0] - q[0]
    Jm = np.zeros((1, 2, model.n_joints))
    point_jacobian_k(cm, cs, p, bi, r[0], r[1], Jm, 0)
    J[:, 3:] = Jm[0]
    return J


def momentum_matrix(model: Model, q, bodies=None) -> np.ndarray:
    """H = [H_b | H_m] (3 × (3+n)) about the UAV CoG; ``bodies`` restricts the sum to a set."""
    cm = compiled(model)
    _, cs, p, c = _frames(model, q)
    nb, n = model.n_bodies, model.n_joints
    Jc, Jt = np.zeros((nb, 2, n)), np.zeros((nb, n))
    cog_jacobians_k(cm, cs, p, c, Jc, Jt)
    mask = np.ones(nb, np.int64)
    if bodies is not None:
        from .model.compiled import body_mask

        mask = body_mask(model, bodies)
    Hb, Hm = np.zeros((3, 3)), np.zeros((3, n))
    momentum_matrix_k(cm, mask, p[0], c, Jc, Jt, Hb, Hm)
    return np.hstack([Hb, Hm])


def momentum(model: Model, q, qd, bodies=None) -> np.ndarray:
    """L = (P_x, P_y, K) in kg·m/s and kg·m²/s; K about the UAV CoG."""
    return momentum_matrix(model, q, bodies) @ np.asarray(qd, float)


def system_cog(model: Model, q, bodies=None) -> np.ndarray:
    """CoG (world, m) of the whole system or of the named bodies."""
    _, _, c = frames(model, q)
    idx, m, total = _set_masses(model, None if bodies is None else tuple(bodies))
    return (m * c[idx]).sum(0) / total


@lru_cache(maxsize=64)
def _set_masses(model: Model, bodies: tuple[str, ...] | None):
    """(body indices, masses as a column, total mass) of a body set: the start solver asks for
    the same sets' CoGs dozens of times per call."""
    idx = np.arange(model.n_bodies) if bodies is None else np.array([model.body_index(b) for b in bodies], np.int64)
    m = compiled(model).mass[idx]
    return idx, m[:, None], m.sum()


def generalized_jacobian(model: Model, q, L, body: str, local=(0.0, 0.0)):
    """(J*, p₀) with v_e = J* q̇_m + p₀ at momentum L (study eqs 2.2.8–2.2.9, Umetani–Yoshida;
    docs/equations.md, "Generalized Jacobian")."""
    H = momentum_matrix(model, q)
    J = point_jacobian(model, q, body, local)
    Hb_inv = np.linalg.inv(H[:, :3])
    Jstar = J[:, 3:] - J[:, :3] @ Hb_inv @ H[:, 3:]
    p0 = J[:, :3] @ Hb_inv @ np.asarray(L, float)
    return Jstar, p0
