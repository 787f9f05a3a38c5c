"""The small dense linear algebra of the task stack, compiled (no LAPACK call per step).

A task row is a velocity ``Gb·v_b + Gm·q̇ = target``; :func:`add_row` eliminates the base
velocity through the momentum relation ``v_b = H_b⁻¹ (L − H_m q̇)`` (study §1.3, the generalized
Jacobian), so every row acts on the joint rates only. :func:`solve_stack_k` solves the stack.
"""

from __future__ import annotations

import math

import numpy as np

from .jit import no_alloc
from .kinematics import inv3_k


@no_alloc
def add_row(A, b, r, g0, g1, g2, Gm, target, X, y):
    """Row r of A q̇ = b for a velocity Gb·v_b + Gm·q̇ = target, with v_b = y − X q̇ (study §2.2;
    docs/equations.md, "Task stack")."""
    for k in range(A.shape[1]):
        A[r, k] = Gm[k] - (g0 * X[0, k] + g1 * X[1, k] + g2 * X[2, k])
    b[r] = target - (g0 * y[0] + g1 * y[1] + g2 * y[2])


@no_alloc
def invert(M, k, out, work):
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


@no_alloc
def norm1(M, k):
    best = 0.0
    for j in range(k):
        s = 0.0
        for i in range(k):
            s += abs(M[i, j])
        best = max(best, s)
    return best


@no_alloc
def solve_stack_k(A, b, kind, damping, winv, q0, qd, B, Binv, work, tmp):
    """Solve A q̇ = b (study §2.2, §4.3; docs/equations.md, "Task stack"); returns the
    condition-number estimate (inf if singular).

    kind 0: exact (square A); 1: weighted minimum norm W⁻¹Aᵀ(AW⁻¹Aᵀ)⁻¹b; 2: damped least
    squares W⁻¹Aᵀ(AW⁻¹Aᵀ + λ²I)⁻¹b. For 1 and 2 the secondary velocity q0 is projected into
    the null space, q̇ += q0 − W⁻¹Aᵀ(…)⁻¹A q0.
    """
    m, n = A.shape
    if kind == 0:
        if not invert(A, n, Binv, work):
            return np.inf
        for i in range(n):
            s = 0.0
            for j in range(n):
                s += Binv[i, j] * b[j]
            qd[i] = s
        return norm1(A, n) * norm1(Binv, n)
    for i in range(m):
        for j in range(m):
            s = 0.0
            for k in range(n):
                s += A[i, k] * winv[k] * A[j, k]
            B[i, j] = s + (damping * damping if (kind == 2 and i == j) else 0.0)
    if not invert(B, m, Binv, work):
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
    return math.sqrt(norm1(B, m) * norm1(Binv, m))
