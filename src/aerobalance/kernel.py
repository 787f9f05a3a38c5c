"""The one simulation loop, compiled (DESIGN §3.10). No Python is called per step.

A configuration reaches the loop only as data: the compiled model arrays, the task rows
(``tasks_i``/``tasks_f``, one row per law, codes in :mod:`aerobalance.balancing.base`), body-set
masks and the solver's parameters. Nothing here is specific to one configuration.
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from .balancing.base import (ROW_COG, ROW_DYNAMIC_SLIDER, ROW_EE, ROW_PENDULUM, ROW_STATIC_SLIDER,
                             ROW_WHEEL, ROW_ZRT)
from .dynamics import rnea_k, set_reaction_k
from .jit import jitted, jitted_parallel
from .kinematics import body_point_k, cog_jacobians_k, frames_k, momentum_matrix_k, point_jacobian_k, inv3_k
from .model.compiled import CompiledModel

CAUSES = ("completed", "non-finite", "singular", "crash", "joint-limit", "velocity-limit",
          "uav-translation", "ee-error")
COMPLETED, NONFINITE, SINGULAR, CRASH, JOINT_LIMIT, VELOCITY_LIMIT, UAV_TRANSLATION, EE_ERROR = range(8)
SOLVER_CODES = {"exact": 0, "weighted-min-norm": 1, "damped-least-squares": 2}

# fixed columns of the log; then q, qd, qdd, tau (n each). Without inverse dynamics
# (ipar[I_DYNAMICS] = 0) the reaction columns and tau are NaN.
COLUMNS = ("t", "x", "y", "roll", "vx", "vy", "omega", "ee_x", "ee_y", "ee_x_des", "ee_y_des", "U1", "U2",
           "Px", "Py", "K", "reaction_force_x", "reaction_force_y", "reaction_moment", "net_moment",
           "cond", "payload_fx", "payload_fy", "contact_force", "saturated", "uav_momentum", "K_arm",
           "ee_error")
NCOL = len(COLUMNS)

# indices into the float parameter vector ``par``
(P_DT, P_KPY, P_KDY, P_KIY, P_KPR, P_KDR, P_KIR, P_FF_MASS, P_DAMPING, P_NS_GAIN, P_CRASH, P_COND,
 P_UAV_X, P_EE_ERR, P_TRACK_GAIN, P_PAY_MASS, P_PAY_K, P_PAY_YS, P_IPHI0, P_EE_LX, P_EE_LY) = range(21)
N_PAR = 21
# indices into the integer parameter vector ``ipar``
(I_NSTEPS, I_SOLVER, I_EE_BODY, I_REPORT_SET, I_NS_SET, I_JOINT_LIMITS, I_VEL_LIMITS, I_PAY_ON,
 I_GRASP_STEP, I_SYMPLECTIC, I_DYNAMICS) = range(11)
N_IPAR = 11
DYNAMICS_COLUMNS = ("reaction_force_x", "reaction_force_y", "reaction_moment", "net_moment")


@jitted
def _add_row(A, b, r, g0, g1, g2, Gm, target, X, y):
    """Row r of A q̇ = b for a velocity Gb·v_b + Gm·q̇ = target, with v_b = y − X q̇ (DESIGN §3.2)."""
    for k in range(A.shape[1]):
        A[r, k] = Gm[k] - (g0 * X[0, k] + g1 * X[1, k] + g2 * X[2, k])
    b[r] = target - (g0 * y[0] + g1 * y[1] + g2 * y[2])


@jitted
def _invert(M, k, out, work):
    """Inverse of M[:k,:k] into out[:k,:k]; returns False when singular.

    3 × 3 (every two-joint arm with one mechanism, and a 3R arm's weighted stack) in closed
    form, ≈ 5× faster than elimination and a third of a step's cost before; else Gauss–Jordan
    with partial pivoting.
    """
    if k == 3:
        det = inv3_k(M, out)
        return det != 0.0 and math.isfinite(det)
    for i in range(k):
        for j in range(k):
            work[i, j] = M[i, j]
            out[i, j] = 1.0 if i == j else 0.0
    for col in range(k):
        piv = col
        best = abs(work[col, col])
        for r in range(col + 1, k):
            if abs(work[r, col]) > best:
                best = abs(work[r, col])
                piv = r
        if best < 1e-300:
            return False
        if piv != col:
            for j in range(k):
                work[col, j], work[piv, j] = work[piv, j], work[col, j]
                out[col, j], out[piv, j] = out[piv, j], out[col, j]
        d = 1.0 / work[col, col]
        for j in range(k):
            work[col, j] *= d
            out[col, j] *= d
        for r in range(k):
            if r != col:
                f = work[r, col]
                if f != 0.0:
                    for j in range(k):
                        work[r, j] -= f * work[col, j]
                        out[r, j] -= f * out[col, j]
    return True


@jitted
def _norm1(M, k):
    best = 0.0
    for j in range(k):
        s = 0.0
        for i in range(k):
            s += abs(M[i, j])
        best = max(best, s)
    return best


@jitted
def solve_stack_k(A, b, kind, damping, winv, q0, qd, B, Binv, work, tmp):
    """Solve A q̇ = b (DESIGN §3.4); returns the condition-number estimate (inf if singular).

    kind 0: exact (square A); 1: weighted minimum norm W⁻¹Aᵀ(AW⁻¹Aᵀ)⁻¹b; 2: damped least
    squares W⁻¹Aᵀ(AW⁻¹Aᵀ + λ²I)⁻¹b. For 1 and 2 the secondary velocity q0 is projected into
    the null space, q̇ += q0 − W⁻¹Aᵀ(…)⁻¹A q0.
    """
    m, n = A.shape
    if kind == 0:
        if not _invert(A, n, Binv, work):
            return np.inf
        for i in range(n):
            s = 0.0
            for j in range(n):
                s += Binv[i, j] * b[j]
            qd[i] = s
        return _norm1(A, n) * _norm1(Binv, n)
    for i in range(m):
        for j in range(m):
            s = 0.0
            for k in range(n):
                s += A[i, k] * winv[k] * A[j, k]
            B[i, j] = s + (damping * damping if (kind == 2 and i == j) else 0.0)
    if not _invert(B, m, Binv, work):
        return np.inf
    # tmp = b − A q0; q̇ = q0 + W⁻¹Aᵀ B⁻¹ tmp
    for i in range(m):
        s = b[i]
        for k in range(n):
            s -= A[i, k] * q0[k]
        tmp[i] = s
    for k in range(n):
        s = 0.0
        for i in range(m):
            t = 0.0
            for j in range(m):
                t += Binv[i, j] * tmp[j]
            s += A[i, k] * t
        qd[k] = q0[k] + winv[k] * s
    return math.sqrt(_norm1(B, m) * _norm1(Binv, m))


@jitted
def _set_cog(cm, mask, c, rb, out):
    """Mass of a body set and its CoG relative to r_B (world axes) into out."""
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


@jitted
def run_k(cm, tasks_i, tasks_f, sets, ipar, par, winv, qlo, qhi, vlim, traj_pos, traj_vel, qb0, qm0, out):
    """Simulate ``ipar[I_NSTEPS]`` steps from the balanced start; log one row per step in ``out``.

    Returns (rows logged, cause code, detail (joint index or −1), last condition number).
    """
    nb = cm.parent.shape[0]
    n = cm.n_joints
    nt = tasks_i.shape[0]
    n_steps = ipar[I_NSTEPS]
    dt = par[P_DT]
    g = cm.gravity
    m_rows = 0
    for t in range(nt):
        m_rows += 2 if (tasks_i[t, 0] == ROW_EE or tasks_i[t, 0] == ROW_COG) else 1
    # state and scratch (allocated once per run)
    qb = qb0.copy()
    qm = qm0.copy()
    L = np.zeros(3)
    iy = 0.0
    iphi = par[P_IPHI0]
    y0 = qb0[1]
    x0 = qb0[0]
    theta = np.zeros(nb)
    cs = np.zeros((nb, 2))
    p = np.zeros((nb, 2))
    c = np.zeros((nb, 2))
    Jc = np.zeros((nb, 2, n))
    Jt = np.zeros((nb, n))
    Hb = np.zeros((3, 3))
    Hm = np.zeros((3, n))
    Hbs = np.zeros((3, 3))
    Hms = np.zeros((3, n))
    zrt_hb = np.zeros((nt, 3, 3))
    zrt_hm = np.zeros((nt, 3, n))
    X = np.zeros((3, n))
    Hbinv = np.zeros((3, 3))
    yv = np.zeros(3)
    A = np.zeros((m_rows, n))
    b = np.zeros(m_rows)
    B = np.zeros((max(m_rows, n), max(m_rows, n)))
    Binv = np.zeros_like(B)
    work = np.zeros_like(B)
    tmp = np.zeros(max(m_rows, n))
    Gm = np.zeros(n)
    Je = np.zeros((1, 2, n))
    qd = np.zeros(n)
    qd_prev = np.zeros(n)
    qdd = np.zeros(n)
    q0 = np.zeros(n)
    vb = np.zeros(3)
    vb_prev = np.zeros(3)
    ab = np.zeros(3)
    tau = np.zeros(n)
    wrench = np.zeros((nb, 6))
    acc = np.zeros((nb, 6))
    fext = np.zeros((nb, 2))
    fpt = np.zeros((nb, 2))
    react = np.zeros(3)
    ee = np.zeros(2)
    ve_prev = np.zeros(2)
    ve_prev2 = np.zeros(2)
    cog = np.zeros(2)
    cog2 = np.zeros(2)
    lawstate = np.zeros((nt, 6))
    ee_body = ipar[I_EE_BODY]
    ee_local = np.array([par[P_EE_LX], par[P_EE_LY]])
    all_but_base = np.ones(nb, np.int64)
    all_but_base[0] = 0
    full = np.ones(nb, np.int64)
    cause = COMPLETED
    detail = -1
    cond = 1.0
    logged = 0
    fx = 0.0
    fy = 0.0
    contact = 0.0
    symplectic = ipar[I_SYMPLECTIC] != 0
    # inverse dynamics only feeds the log, except for the laws that read a reaction moment
    dynamics = ipar[I_DYNAMICS] != 0
    for t in range(nt):
        if tasks_i[t, 0] == ROW_WHEEL or tasks_i[t, 0] == ROW_DYNAMIC_SLIDER:
            dynamics = True
    if not dynamics:
        tau[:] = np.nan
        react[:] = np.nan
    net = np.nan
    for k in range(n_steps + 1):
        # 1. kinematics and momentum matrix at q_k
        frames_k(cm, qb, qm, theta, cs, p, c)
        cog_jacobians_k(cm, cs, p, c, Jc, Jt)
        cphi, sphi = cs[0, 0], cs[0, 1]
        momentum_matrix_k(cm, full, p[0], c, Jc, Jt, Hb, Hm)
        if symplectic and k > 0:
            # the gravity moment of the last interval, taken at the new positions q_k
            L[2] -= dt * g * Hb[1, 2]
        inv3_k(Hb, Hbinv)
        for i in range(3):
            for j in range(n):
                X[i, j] = Hbinv[i, 0] * Hm[0, j] + Hbinv[i, 1] * Hm[1, j] + Hbinv[i, 2] * Hm[2, j]
            yv[i] = Hbinv[i, 0] * L[0] + Hbinv[i, 1] * L[1] + Hbinv[i, 2] * L[2]
        body_point_k(cs, p, ee_body, ee_local, ee)
        point_jacobian_k(cm, cs, p, ee_body, ee[0], ee[1], Je, 0)  # for the EE rows and v_e
        # external force of the payload at k (DESIGN §3.8), acceleration from the previous step
        fx = 0.0
        fy = 0.0
        if ipar[I_PAY_ON] != 0:
            mp = par[P_PAY_MASS]
            if k >= ipar[I_GRASP_STEP]:
                ax = 0.0
                ay = 0.0
                if k >= ipar[I_GRASP_STEP] + 2:
                    ax = (ve_prev[0] - ve_prev2[0]) / dt
                    ay = (ve_prev[1] - ve_prev2[1]) / dt
                contact = max(0.0, par[P_PAY_K] * (par[P_PAY_YS] - ee[1]))
                fx = -mp * ax
                fy = mp * (-g - ay) + contact
            else:
                contact = mp * g
        # 2. task rows from state k (lagged quantities from k−1)
        r = 0
        for t in range(nt):
            kind = tasks_i[t, 0]
            if kind == ROW_EE:
                kp = par[P_TRACK_GAIN]
                _add_row(A, b, r, 1.0, 0.0, -(ee[1] - qb[1]), Je[0, 0],
                         traj_vel[k, 0] + kp * (traj_pos[k, 0] - ee[0]), X, yv)
                _add_row(A, b, r + 1, 0.0, 1.0, ee[0] - qb[0], Je[0, 1],
                         traj_vel[k, 1] + kp * (traj_pos[k, 1] - ee[1]), X, yv)
                r += 2
                continue
            if kind == ROW_COG:
                mcw = momentum_matrix_k(cm, sets[tasks_i[t, 1]], p[0], c, Jc, Jt, Hbs, Hms)
                _set_cog(cm, sets[tasks_i[t, 1]], c, p[0], cog)
                marm = _set_cog(cm, sets[tasks_i[t, 2]], c, p[0], cog2)
                if k == 0:
                    lawstate[t, 0], lawstate[t, 1] = cog[0], cog[1]
                    lawstate[t, 2], lawstate[t, 3] = cog2[0], cog2[1]
                ratio = marm / mcw
                tx = lawstate[t, 0] - ratio * (cog2[0] - lawstate[t, 2])
                ty = lawstate[t, 1]
                if tasks_i[t, 3] == 2:
                    ty -= ratio * (cog2[1] - lawstate[t, 3])
                for j in range(n):
                    Gm[j] = Hms[0, j] / mcw
                _add_row(A, b, r, 0.0, 0.0, -cog[1], Gm, (tx - cog[0]) / dt, X, yv)
                for j in range(n):
                    Gm[j] = Hms[1, j] / mcw
                _add_row(A, b, r + 1, 0.0, 0.0, cog[0], Gm, (ty - cog[1]) / dt, X, yv)
                r += 2
                continue
            j = tasks_i[t, 1]
            if kind == ROW_ZRT:
                # kept per law: the same matrices give the arm side's momentum after the solve
                momentum_matrix_k(cm, sets[tasks_i[t, 1]], p[0], c, Jc, Jt, zrt_hb[t], zrt_hm[t])
                grav = 0.0
                if tasks_f[t, 0] != 0.0:
                    if symplectic:
                        grav = -g * zrt_hb[t, 1, 2] if k > 0 else 0.0  # at q_k, paired like L
                    elif k == 0:
                        grav = -g * zrt_hb[t, 1, 2]  # τ_−1 = the gravity moment at q₀ (D9)
                    else:
                        grav = lawstate[t, 4]  # at q_{k−1}
                target = lawstate[t, 0] + dt * (grav + lawstate[t, 1] - lawstate[t, 2])
                _add_row(A, b, r, zrt_hb[t, 2, 0], zrt_hb[t, 2, 1], zrt_hb[t, 2, 2], zrt_hm[t, 2], target, X, yv)
                r += 1
                continue
            w = 0.0
            if kind == ROW_STATIC_SLIDER:
                marm = _set_cog(cm, sets[tasks_i[t, 2]], c, p[0], cog)
                moment = marm * cog[0]
                if tasks_f[t, 3] != 0.0:
                    # a held payload counts as the mass its vertical load stands for, at the EE
                    moment += -fy / g * (ee[0] - qb[0])
                xs = -moment / tasks_f[t, 0]
                qstar = xs / cphi + tasks_f[t, 1] * sphi / cphi - tasks_f[t, 2]
                w = (qstar - qm[j]) / dt
            elif kind == ROW_PENDULUM:
                marm = _set_cog(cm, sets[tasks_i[t, 2]], c, p[0], cog)
                xs = -marm / tasks_f[t, 0] * cog[0]
                ox = cphi * tasks_f[t, 3] - sphi * tasks_f[t, 4]
                u = (xs - ox) / tasks_f[t, 1]
                lawstate[t, 1] = 0.0
                if u > 1.0 or u < -1.0:
                    u = max(-1.0, min(1.0, u))
                    lawstate[t, 1] = 1.0
                qstar = -0.5 * math.pi + math.asin(u) - qb[2] - tasks_f[t, 2]
                w = (qstar - qm[j]) / dt
            elif kind == ROW_WHEEL:
                w = qd_prev[j] + dt * lawstate[t, 0] / tasks_f[t, 0]
            elif kind == ROW_DYNAMIC_SLIDER:
                if k == 0:
                    marm = _set_cog(cm, sets[tasks_i[t, 2]], c, p[0], cog)
                    lawstate[t, 0] = -marm * g * cog[0]
                mc, rs = tasks_f[t, 0], tasks_f[t, 1]
                xs = (qm[j] + tasks_f[t, 2] - rs * sphi / cphi) * cphi
                qdd_s = tasks_f[t, 3] * (mc * g * xs - lawstate[t, 0]) / (mc * rs)
                w = qd_prev[j] + dt * qdd_s
            for jj in range(n):
                A[r, jj] = 0.0
            A[r, j] = 1.0
            b[r] = w
            r += 1
        # secondary objective: minimise the horizontal CoG offset of the ns set (thesis ref. [26])
        if ipar[I_NS_SET] >= 0 and par[P_NS_GAIN] != 0.0:
            ms = momentum_matrix_k(cm, sets[ipar[I_NS_SET]], p[0], c, Jc, Jt, Hbs, Hms)
            _set_cog(cm, sets[ipar[I_NS_SET]], c, p[0], cog)
            for jj in range(n):
                gx = Hms[0, jj] / ms + cog[1] * X[2, jj]
                q0[jj] = -par[P_NS_GAIN] * cog[0] * gx
        # 3. solve the stack, then the base velocity
        cond = solve_stack_k(A, b, ipar[I_SOLVER], par[P_DAMPING], winv, q0, qd, B, Binv, work, tmp)
        finite = True
        for jj in range(n):
            if not math.isfinite(qd[jj]):
                finite = False
        if not finite or not math.isfinite(cond):
            cause = SINGULAR if not math.isfinite(cond) else NONFINITE
            break
        if cond > par[P_COND]:
            cause = SINGULAR
            break
        for i in range(3):
            s = yv[i]
            for jj in range(n):
                s -= X[i, jj] * qd[jj]
            vb[i] = s
        # 4. PID from state k, integrals up to k−1 (DESIGN §3.9)
        ey = qb[1] - y0
        U1 = par[P_FF_MASS] * g - par[P_KPY] * ey - par[P_KDY] * vb[1] - par[P_KIY] * iy
        U2 = -par[P_KPR] * qb[2] - par[P_KDR] * vb[2] - par[P_KIR] * iphi
        # arm-side momentum at k for the zero-torque targets of k+1 (same v_B × P pairing as L)
        for t in range(nt):
            if tasks_i[t, 0] == ROW_ZRT:
                mask = sets[tasks_i[t, 1]]
                Ka = zrt_hb[t, 2, 0] * vb[0] + zrt_hb[t, 2, 1] * vb[1] + zrt_hb[t, 2, 2] * vb[2]
                Pax = zrt_hb[t, 0, 0] * vb[0] + zrt_hb[t, 0, 2] * vb[2]
                Pay = zrt_hb[t, 1, 1] * vb[1] + zrt_hb[t, 1, 2] * vb[2]
                for jj in range(n):
                    Ka += zrt_hm[t, 2, jj] * qd[jj]
                    Pax += zrt_hm[t, 0, jj] * qd[jj]
                    Pay += zrt_hm[t, 1, jj] * qd[jj]
                tq = 0.0
                if tasks_f[t, 0] != 0.0:
                    lawstate[t, 4] = -g * zrt_hb[t, 1, 2]
                    # the payload hangs on the arm side: without the gravity term its load, like
                    # the arm's weight, is left to the UAV (else the arm must store its impulse)
                    if mask[ee_body] != 0:
                        tq += (ee[0] - qb[0]) * fy - (ee[1] - qb[1]) * fx
                lawstate[t, 0] = Ka
                lawstate[t, 1] = tq
                lawstate[t, 2] = vb[0] * Pay - vb[1] * Pax
        # 7. inverse dynamics with backward-difference accelerations (zero at k = 0)
        for i in range(3):
            ab[i] = (vb[i] - vb_prev[i]) / dt if k > 0 else 0.0
        for jj in range(n):
            qdd[jj] = (qd[jj] - qd_prev[jj]) / dt if k > 0 else 0.0
        if dynamics:
            fext[ee_body, 0] = fx
            fext[ee_body, 1] = fy
            fpt[ee_body, 0] = ee[0]
            fpt[ee_body, 1] = ee[1]
            rnea_k(cm, cs, p, c, vb, ab, qd, qdd, fext, fpt, tau, wrench, acc)
            for t in range(nt):
                if tasks_i[t, 0] == ROW_WHEEL or tasks_i[t, 0] == ROW_DYNAMIC_SLIDER:
                    set_reaction_k(wrench, sets[tasks_i[t, 2]], react)
                    lawstate[t, 0] = react[2]  # T_k, used at k+1
            set_reaction_k(wrench, all_but_base, react)
            net = react[2]
            set_reaction_k(wrench, sets[ipar[I_REPORT_SET]], react)
        ee_err = math.hypot(ee[0] - traj_pos[k, 0], ee[1] - traj_pos[k, 1])
        # log state k
        row = out[k]
        row[0] = k * dt
        row[1], row[2], row[3] = qb[0], qb[1], qb[2]
        row[4], row[5], row[6] = vb[0], vb[1], vb[2]
        row[7], row[8] = ee[0], ee[1]
        row[9], row[10] = traj_pos[k, 0], traj_pos[k, 1]
        row[11], row[12] = U1, U2
        row[13], row[14], row[15] = L[0], L[1], L[2]
        row[16], row[17], row[18] = react[0], react[1], react[2]
        row[19] = net
        row[20] = cond
        row[21], row[22], row[23] = fx, fy, contact
        sat = 0.0
        karm = 0.0
        for t in range(nt):
            if tasks_i[t, 0] == ROW_PENDULUM:
                sat = max(sat, lawstate[t, 1])
            if tasks_i[t, 0] == ROW_ZRT:
                karm = lawstate[t, 0]  # K_arm at k, set after the solve
        row[24] = sat
        row[25] = cm.inertia[0] * vb[2]
        row[26] = karm
        row[27] = ee_err
        for jj in range(n):
            row[NCOL + jj] = qm[jj]
            row[NCOL + n + jj] = qd[jj]
            row[NCOL + 2 * n + jj] = qdd[jj]
            row[NCOL + 3 * n + jj] = tau[jj]
        logged = k + 1
        # stop criteria on state k
        if not (math.isfinite(qb[0]) and math.isfinite(qb[1]) and math.isfinite(qb[2])):
            cause = NONFINITE
            break
        if qb[1] - y0 < -par[P_CRASH] or abs(qb[2]) > 1.2:
            cause = CRASH
            break
        if ipar[I_JOINT_LIMITS] != 0:
            for jj in range(n):
                if qm[jj] < qlo[jj] or qm[jj] > qhi[jj]:
                    cause = JOINT_LIMIT
                    detail = jj
            if cause != COMPLETED:
                break
        if ipar[I_VEL_LIMITS] != 0:
            for jj in range(n):
                if abs(qd[jj]) > vlim[jj]:
                    cause = VELOCITY_LIMIT
                    detail = jj
            if cause != COMPLETED:
                break
        if par[P_UAV_X] > 0 and abs(qb[0] - x0) > par[P_UAV_X]:
            cause = UAV_TRANSLATION
            break
        if par[P_EE_ERR] > 0 and ee_err > par[P_EE_ERR]:
            cause = EE_ERROR
            break
        if k == n_steps:
            break
        # 5. momentum update with U_k, gravity and external forces at k (DESIGN §3.3)
        vxp = vb[0] * L[1] - vb[1] * L[0]
        dxm = ee[0] - qb[0]
        dym = ee[1] - qb[1]
        L[0] += dt * (-U1 * sphi + fx)
        L[1] += dt * (U1 * cphi - Hb[0, 0] * g + fy)
        L[2] += dt * (U2 + dxm * fy - dym * fx - vxp)
        if not symplectic:
            L[2] -= dt * g * Hb[1, 2]
        # end-effector velocity at k, for the payload's acceleration at k+1
        ve_prev2[0], ve_prev2[1] = ve_prev[0], ve_prev[1]
        ve_prev[0] = vb[0] - vb[2] * (ee[1] - qb[1])
        ve_prev[1] = vb[1] + vb[2] * (ee[0] - qb[0])
        for jj in range(n):
            ve_prev[0] += Je[0, 0, jj] * qd[jj]
            ve_prev[1] += Je[0, 1, jj] * qd[jj]
        # 6. PID integrals, then positions
        iy += dt * ey
        iphi += dt * qb[2]
        for i in range(3):
            qb[i] += dt * vb[i]
            vb_prev[i] = vb[i]
        for jj in range(n):
            qm[jj] += dt * qd[jj]
            qd_prev[jj] = qd[jj]
    return logged, cause, detail, cond


@jitted_parallel
def run_batch_k(cm, tasks_i, tasks_f, sets, ipar, par, winv, qlo, qhi, vlim, traj_pos, traj_vel, qb0, qm0, out,
                status):
    """Many runs of one array layout in parallel; run r uses the r-th slice of every stacked input.

    Every argument of :func:`run_k` gets a leading run axis, the fields of ``cm`` included (so
    masses, placements, limits and gains may differ per run); ``status[r]`` gets run r's result.
    """
    for r in prange(ipar.shape[0]):
        cmr = CompiledModel(cm.parent[r], cm.jtype[r], cm.qidx[r], cm.origin[r], cm.alpha[r], cm.mass[r],
                            cm.inertia[r], cm.com[r], cm.gravity[r], cm.n_joints[r])
        res = run_k(cmr, tasks_i[r], tasks_f[r], sets[r], ipar[r], par[r], winv[r], qlo[r], qhi[r], vlim[r],
                    traj_pos[r], traj_vel[r], qb0[r], qm0[r], out[r])
        status[r, 0] = res[0]
        status[r, 1] = res[1]
        status[r, 2] = res[2]
        status[r, 3] = res[3]


@jitted
def column_stats_k(data, stats):
    """Per column of a log, one pass: min, max, sum of squares, and max |·| from step 1 (step 0
    has zero accelerations by convention) into ``stats[0:4]``; NaN anywhere in a column makes its
    statistics NaN, as numpy's reductions would."""
    rows, cols = data.shape
    stats[0, :] = np.inf
    stats[1, :] = -np.inf
    stats[2:4, :] = 0.0
    bad = np.zeros(cols, np.bool_)
    for i in range(rows):  # row by row: the log is C-ordered
        for j in range(cols):
            v = data[i, j]
            bad[j] |= math.isnan(v)
            stats[0, j] = min(stats[0, j], v)
            stats[1, j] = max(stats[1, j], v)
            stats[2, j] += v * v
            if i > 0:
                stats[3, j] = max(stats[3, j], abs(v))
    for j in range(cols):
        if bad[j]:
            stats[:, j] = np.nan
