"""Planar recursive Newton–Euler inverse dynamics on the moving UAV (study §3.1, §3.3;
docs/equations.md, "Inverse dynamics"), and the forward dynamics of the floating tree from it.

Given the base motion (v_b, a_b), the joints (q, q̇, q̈) and external point forces, the
forward pass gives every body's angular velocity and acceleration and its CoG acceleration;
the backward pass gives the wrench each body receives from its parent, hence every joint
torque (N·m, or N for a prismatic joint). The wrench a set of bodies exerts on the bodies
holding it follows from the same per-body inertial wrenches: T_S = −Σ_{i∈S} M_i with
M_i = I_i α_i + (c_i − r_B) × m_i (a_ci − g⃗) − (r_f − r_B) × F_ext,i (moment about r_B).
"""

from __future__ import annotations

import numpy as np

from .jit import no_alloc
from .kinematics import _frames, _split, compiled
from .model.compiled import PRISMATIC, REVOLUTE, body_mask
from .model.core import Model


@no_alloc
def rnea_k(cm, cs, p, c, vb, ab, qd, qdd, fext, fpt, tau, wrench, acc):
    """Inverse dynamics; writes joint torques ``tau`` (n) and per-body terms.

    Parameters
    ----------
    cs, p, c : body (cos θ, sin θ), joint origins, CoGs from :func:`frames_k`
    vb, ab : (3,) base velocity (ẋ, ẏ, ω) and acceleration, world axes
    qd, qdd : (n,) joint velocities and accelerations
    fext : (nb, 2) external force on each body, N (world)
    fpt : (nb, 2) world point where that force acts, m
    tau : (n,) out: joint generalized forces
    wrench : (nb, 6) out: [f_x, f_y, n] from the parent at p_i, then the body's own
        inertial-minus-applied force (x, y) and moment M_i about r_B
    acc : (nb, 6) scratch: ω, α, v_p (2), a_p (2) of each body frame origin
    """
    nb = cm.parent.shape[0]
    g = cm.gravity
    # forward pass: body 0 is the UAV
    acc[0, 0], acc[0, 1] = vb[2], ab[2]
    acc[0, 2], acc[0, 3], acc[0, 4], acc[0, 5] = vb[0], vb[1], ab[0], ab[1]
    for i in range(1, nb):
        par = cm.parent[i]
        w, al = acc[par, 0], acc[par, 1]
        sx = p[i, 0] - p[par, 0]
        sy = p[i, 1] - p[par, 1]
        vx = acc[par, 2] - w * sy
        vy = acc[par, 3] + w * sx
        ax = acc[par, 4] - al * sy - w * w * sx
        ay = acc[par, 5] + al * sx - w * w * sy
        if cm.jtype[i] == REVOLUTE:
            k = cm.qidx[i]
            w += qd[k]
            al += qdd[k]
        elif cm.jtype[i] == PRISMATIC:
            k = cm.qidx[i]
            ux, uy = cs[i, 0], cs[i, 1]
            vx += ux * qd[k]
            vy += uy * qd[k]
            # Coriolis 2 ω × (u q̇) plus the slide acceleration
            ax += ux * qdd[k] - 2.0 * acc[par, 0] * uy * qd[k]
            ay += uy * qdd[k] + 2.0 * acc[par, 0] * ux * qd[k]
        acc[i, 0], acc[i, 1], acc[i, 2], acc[i, 3], acc[i, 4], acc[i, 5] = w, al, vx, vy, ax, ay
    for i in range(nb):
        ex = c[i, 0] - p[i, 0]
        ey = c[i, 1] - p[i, 1]
        w, al = acc[i, 0], acc[i, 1]
        acx = acc[i, 4] - al * ey - w * w * ex
        acy = acc[i, 5] + al * ex - w * w * ey
        m = cm.mass[i]
        fx = m * acx - fext[i, 0]
        fy = m * (acy + g) - fext[i, 1]
        wrench[i, 3] = fx
        wrench[i, 4] = fy
        dx = c[i, 0] - p[0, 0]
        dy = c[i, 1] - p[0, 1]
        rx = fpt[i, 0] - p[0, 0]
        ry = fpt[i, 1] - p[0, 1]
        wrench[i, 5] = cm.inertia[i] * al + dx * m * (acy + g) - dy * m * acx - (rx * fext[i, 1] - ry * fext[i, 0])
        # own part of the wrench from the parent, moment about p_i
        wrench[i, 0] = fx
        wrench[i, 1] = fy
        wrench[i, 2] = (
            cm.inertia[i] * al
            + ex * m * (acy + g)
            - ey * m * acx
            - ((fpt[i, 0] - p[i, 0]) * fext[i, 1] - (fpt[i, 1] - p[i, 1]) * fext[i, 0])
        )
    # backward pass: children after parents, so sweep from the leaves
    for i in range(nb - 1, 0, -1):
        par = cm.parent[i]
        sx = p[i, 0] - p[par, 0]
        sy = p[i, 1] - p[par, 1]
        wrench[par, 0] += wrench[i, 0]
        wrench[par, 1] += wrench[i, 1]
        wrench[par, 2] += wrench[i, 2] + sx * wrench[i, 1] - sy * wrench[i, 0]
        k = cm.qidx[i]
        if cm.jtype[i] == REVOLUTE:
            tau[k] = wrench[i, 2]
        elif cm.jtype[i] == PRISMATIC:
            tau[k] = cs[i, 0] * wrench[i, 0] + cs[i, 1] * wrench[i, 1]


@no_alloc
def generalized_forces_k(cm, cs, p, c, vb, ab, qd, qdd, fext, fpt, tau, wrench, acc, out):
    """The floating-base inverse dynamics Q = M(q) q̈ + h(q, q̇) − Jᵀ F_ext in our coordinates:
    ``out[:3]`` the force (N) and the moment about the UAV CoG (N·m) the UAV needs, world axes;
    ``out[3:]`` the joint forces and torques (:func:`rnea_k`)."""
    rnea_k(cm, cs, p, c, vb, ab, qd, qdd, fext, fpt, tau, wrench, acc)
    for i in range(3):
        out[i] = wrench[0, i]
    for j in range(tau.shape[0]):
        out[3 + j] = tau[j]


@no_alloc
def forward_dynamics_k(cm, cs, p, c, vb, qd, Q, fext, fpt, fzero, zb, zq, eb, eq, tau, wrench, acc, bias, M, out):
    """q̈ (3 + n, base first) of the floating tree at (q, q̇) under the generalized forces ``Q``
    (as :func:`generalized_forces_k` returns them: the UAV's force and moment, the joint
    torques) and the external point forces ``fext`` at ``fpt``.

    M(q) column by column from the inverse dynamics at zero velocity and unit accelerations, less
    its value at zero acceleration (the unit-vector method: Walker & Orin, *J. Dyn. Syst. Meas.
    Control* 104, 1982, method 1); the bias h = ID(q, q̇, 0) with the external forces; then
    M q̈ = Q − h by Cholesky (M is symmetric positive definite). Scratch: ``fzero`` (nb, 2) of
    zeros, ``zb``, ``eb`` (3), ``zq``, ``eq`` (n), ``bias`` (3 + n); ``M`` ((3 + n)², written: its
    Cholesky factor in the lower triangle). Returns False when M is not positive definite.
    """
    k = 3 + qd.shape[0]
    zb[:] = 0.0
    eb[:] = 0.0
    zq[:] = 0.0
    eq[:] = 0.0
    generalized_forces_k(cm, cs, p, c, zb, eb, zq, eq, fzero, fpt, tau, wrench, acc, bias)  # gravity only
    for j in range(k):
        if j < 3:
            eb[j] = 1.0
        else:
            eq[j - 3] = 1.0
        generalized_forces_k(cm, cs, p, c, zb, eb, zq, eq, fzero, fpt, tau, wrench, acc, out)
        for i in range(k):
            M[i, j] = out[i] - bias[i]
        if j < 3:
            eb[j] = 0.0
        else:
            eq[j - 3] = 0.0
    generalized_forces_k(cm, cs, p, c, vb, eb, qd, eq, fext, fpt, tau, wrench, acc, bias)  # h, applied forces in
    for i in range(k):
        out[i] = Q[i] - bias[i]
    # Cholesky M = L Lᵀ in place (lower triangle), then L y = Q − h and Lᵀ q̈ = y
    for j in range(k):
        d = M[j, j]
        for r in range(j):
            d -= M[j, r] * M[j, r]
        if not d > 0.0:
            return False
        M[j, j] = d**0.5
        for i in range(j + 1, k):
            s = M[i, j]
            for r in range(j):
                s -= M[i, r] * M[j, r]
            M[i, j] = s / M[j, j]
    for i in range(k):
        s = out[i]
        for r in range(i):
            s -= M[i, r] * out[r]
        out[i] = s / M[i, i]
    for i in range(k - 1, -1, -1):
        s = out[i]
        for r in range(i + 1, k):
            s -= M[r, i] * out[r]
        out[i] = s / M[i, i]
    return True


@no_alloc
def set_reaction_k(wrench, mask, out):
    """Force (x, y) and moment about r_B that the bodies in ``mask`` exert on their supports."""
    out[0] = out[1] = out[2] = 0.0
    for i in range(wrench.shape[0]):
        if mask[i] != 0:
            out[0] -= wrench[i, 3]
            out[1] -= wrench[i, 4]
            out[2] -= wrench[i, 5]


def _point_forces(model: Model, forces) -> tuple[np.ndarray, np.ndarray]:
    """(fext, fpt) of the kernels from a list of (body, world point (m), world force (N))."""
    fext, fpt = np.zeros((model.n_bodies, 2)), np.zeros((model.n_bodies, 2))
    for body, point, force in forces or ():
        i = model.body_index(body)
        fext[i] += force
        fpt[i] = point
    return fext, fpt


def inverse_dynamics(model: Model, q, qd, qdd, forces=None, bodies=None):
    """Joint torques and the reaction of a body set on the UAV (study §3.1; docs/equations.md, "Inverse dynamics").

    Parameters
    ----------
    model : Model
    q, qd, qdd : array (3 + n,)
        Configuration, velocity and acceleration, base first (m, rad; /s; /s²).
    forces : list of (body, world point (m), world force (N)), optional
        External forces, e.g. a payload at the end-effector.
    bodies : iterable of str, optional
        The set whose reaction is returned; default every body but the UAV.

    Returns
    -------
    dict with ``tau`` (n,), joint generalized forces (N·m or N); ``reaction`` (3,), the force
    (N) and moment about the UAV CoG (N·m) the set exerts on what holds it; ``base`` (3,),
    the wrench (about the UAV CoG) needed on the UAV itself, i.e. the base rows of a
    floating-base RNEA.
    """
    cm = compiled(model)
    qb, qm = _split(model, q)
    vb, vm = _split(model, qd)
    abase, am = _split(model, qdd)
    nb, n = model.n_bodies, model.n_joints
    _, cs, p, c = _frames(model, q)
    fext, fpt = _point_forces(model, forces)
    tau, wrench, acc = np.zeros(n), np.zeros((nb, 6)), np.zeros((nb, 6))
    rnea_k(cm, cs, p, c, vb, abase, vm, am, fext, fpt, tau, wrench, acc)
    if bodies is None:
        mask = np.ones(nb, np.int64)
        mask[0] = 0
    else:
        mask = body_mask(model, bodies)
    reaction = np.zeros(3)
    set_reaction_k(wrench, mask, reaction)
    base = wrench[0, :3].copy()  # about r_B = p_0
    return {"tau": tau, "reaction": reaction, "base": base}


def forward_dynamics(model: Model, q, qd, Q, forces=None) -> np.ndarray:
    """q̈ (3 + n, base first) of the floating tree: the inverse of :func:`inverse_dynamics`.

    Parameters
    ----------
    model : Model
    q, qd : array (3 + n,)
        Configuration and velocity, base first (m, rad; /s).
    Q : array (3 + n,)
        Generalized forces: the force on the UAV (N, world x and y) and its moment about the UAV
        CoG (N·m), then each joint's force or torque (N or N·m).
    forces : list of (body, world point (m), world force (N)), optional
        External point forces, as for :func:`inverse_dynamics`.

    Returns
    -------
    array (3 + n,): (ẍ, ÿ, φ̈, q̈_m), m/s² and rad/s².
    """
    cm = compiled(model)
    vb, vm = _split(model, qd)
    Q = np.ascontiguousarray(Q, dtype=float)
    nb, n = model.n_bodies, model.n_joints
    if Q.shape != (3 + n,):
        raise ValueError(f"Q: must have length 3 + n_joints = {3 + n}, got shape {Q.shape}")
    _, cs, p, c = _frames(model, q)
    fext, fpt = _point_forces(model, forces)
    k = 3 + n
    out, M = np.zeros(k), np.zeros((k, k))
    scratch = (np.zeros((nb, 2)), np.zeros(3), np.zeros(n), np.zeros(3), np.zeros(n), np.zeros(n))
    ok = forward_dynamics_k(
        cm, cs, p, c, vb, vm, Q, fext, fpt, *scratch, np.zeros((nb, 6)), np.zeros((nb, 6)), np.zeros(k), M, out
    )
    if not ok:
        raise ValueError(f"{model.name}: the mass matrix is not positive definite (a massless body at a chain's end?)")
    return out
