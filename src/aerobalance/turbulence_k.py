"""The Dryden filters' recurrences, compiled (docs/wind.md): a 19 s run's 19,000 steps of the
exact Gauss–Markov u and the second-order w state took 26 ms in Python, half a robustness run."""

from __future__ import annotations

from .jit import jitted


@jitted
def dryden_recurrences_k(a, b, noise_u, p00, p01, p10, p11, drive, c0, c1, uk, x0, x1, u, w):
    """u_{k+1} = a u_k + b ε_k and x_{k+1} = Φ x_k + drive_{k+1}, w_k = c·x_k (see
    :func:`aerobalance.wind.turbulence`), in the same order of operations as there, into ``u``, ``w``."""
    n = u.shape[0]
    for k in range(n):
        u[k] = uk
        w[k] = c0 * x0 + c1 * x1
        if k + 1 < n:
            uk = a * uk + b * noise_u[k + 1]
            x0, x1 = p00 * x0 + p01 * x1 + drive[k + 1, 0], p10 * x0 + p11 * x1 + drive[k + 1, 1]
