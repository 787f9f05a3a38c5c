"""The task-stack solvers (study §4.1, §4.3) and the stop on singular stacks (docs/design.md).

``kernel.solve_stack_k`` is called directly on random numpy problems (sizes of the presets: 2–3
rows, 3–4 joints) and through scenarios. Tolerances: the solves are Gauss–Jordan on at most 4 × 4
matrices with condition < 1e4, so residuals are held to 1e-11 relative to ‖A‖‖q̇‖ + ‖b‖.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import null_space

import aerobalance as ab
from aerobalance import kinematics as kin
from aerobalance.kernel import SOLVER_CODES, solve_stack_k
from aerobalance.model import uam
from aerobalance.scenario import Solver, Start, Stops
from aerobalance.trajectories import Hold

EXACT, WMN, DLS = (SOLVER_CODES[k] for k in ("exact", "weighted-min-norm", "damped-least-squares"))
RTOL = 1e-11
rng = np.random.default_rng(5)


def solve(A, b, kind, damping=0.0, w=None, q0=None):
    """(q̇, condition estimate) from the kernel's solver; W = diag(w) (default I)."""
    m, n = A.shape
    k = max(m, n)
    winv = 1.0 / (np.ones(n) if w is None else np.asarray(w, float))
    qd = np.zeros(n)
    cond = solve_stack_k(
        np.ascontiguousarray(A),
        np.asarray(b, float),
        kind,
        damping,
        winv,
        np.zeros(n) if q0 is None else np.asarray(q0, float),
        qd,
        np.zeros((k, k)),
        np.zeros((k, k)),
        np.zeros((k, k)),
        np.zeros(k),
    )
    return qd, cond


def residual_ok(A, b, qd):
    return np.linalg.norm(A @ qd - b) <= RTOL * (np.linalg.norm(A) * np.linalg.norm(qd) + np.linalg.norm(b))


def problems(count=50):
    """Random consistent stacks (m, n) in {(2, 3), (3, 4), (2, 4)} with positive weights."""
    for i in range(count):
        m, n = ((2, 3), (3, 4), (2, 4))[i % 3]
        yield rng.normal(size=(m, n)), rng.normal(size=m), rng.uniform(0.2, 5.0, n)


def test_exact_solves_square_rows_and_reports_the_1_norm_condition():
    for _ in range(50):
        n = rng.integers(2, 5)
        A, b = rng.normal(size=(n, n)), rng.normal(size=n)
        qd, cond = solve(A, b, EXACT)
        assert residual_ok(A, b, qd)
        # the estimate is ‖A‖₁‖A⁻¹‖₁ exactly (docs/design.md: speed: cheap, no SVD)
        assert cond == pytest.approx(np.linalg.cond(A, 1), rel=1e-9)


def test_weighted_min_norm_meets_its_rows_with_the_smallest_w_norm():
    """Study eq. 4.3.5: among all q̇ with A q̇ = b, W⁻¹Aᵀ(AW⁻¹Aᵀ)⁻¹b minimises q̇ᵀWq̇; random
    solutions (that one plus random null-space vectors) all have a larger W-norm."""
    for A, b, w in problems():
        qd, cond = solve(A, b, WMN, w=w)
        assert residual_ok(A, b, qd) and np.isfinite(cond)
        N = null_space(A)
        best = qd @ (w * qd)
        for z in rng.normal(size=(20, N.shape[1])):
            other = qd + N @ z
            assert residual_ok(A, b, other)
            assert other @ (w * other) > best
        # W = I is the Moore–Penrose right pseudo-inverse (eq. 4.3.6)
        qd_pinv, _ = solve(A, b, WMN)
        np.testing.assert_allclose(qd_pinv, np.linalg.pinv(A) @ b, rtol=1e-9, atol=1e-12)


def test_dls_trades_residual_for_norm_monotonically_in_lambda():
    """DLS minimises ‖Aq̇ − b‖² + λ²‖q̇‖²_W: as λ grows the residual never falls and the W-norm
    never grows; λ → 0 recovers the weighted minimum norm, λ = 0 is it."""
    lams = np.concatenate([[0.0], np.logspace(-4, 1, 30)])
    for A, b, w in problems(30):
        res, norm = [], []
        for lam in lams:
            qd, _ = solve(A, b, DLS, damping=lam, w=w)
            res.append(np.linalg.norm(A @ qd - b))
            norm.append(np.sqrt(qd @ (w * qd)))
        assert np.all(np.diff(res) >= -1e-12) and np.all(np.diff(norm) <= 1e-12)
        assert res[0] <= RTOL * (np.linalg.norm(A) * norm[0] + np.linalg.norm(b))
        np.testing.assert_allclose(solve(A, b, DLS, w=w)[0], solve(A, b, WMN, w=w)[0], rtol=1e-12)


def test_null_space_term_never_changes_the_primary_rows():
    """Weighted minimum norm: A q̇ is the same with or without q̇₀ (to round-off), and the change is
    the W-projection of q̇₀ on the null space. DLS is not a projector: the change of A q̇ is exactly
    λ² (AW⁻¹Aᵀ + λ²I)⁻¹ A q̇₀, O(λ²)."""
    for A, b, w in problems():
        q0 = rng.normal(size=A.shape[1]) * 10
        base, _ = solve(A, b, WMN, w=w)
        with_q0, _ = solve(A, b, WMN, w=w, q0=q0)
        assert np.linalg.norm(A @ (with_q0 - base)) <= RTOL * np.linalg.norm(A) * np.linalg.norm(q0)
        winv = 1 / w
        P = np.eye(A.shape[1]) - (winv[:, None] * A.T) @ np.linalg.solve((A * winv) @ A.T, A)
        np.testing.assert_allclose(with_q0 - base, P @ q0, rtol=1e-9, atol=1e-12)
        lam = 0.05
        d0, _ = solve(A, b, DLS, damping=lam, w=w)
        d1, _ = solve(A, b, DLS, damping=lam, w=w, q0=q0)
        B = (A * winv) @ A.T + lam**2 * np.eye(A.shape[0])
        np.testing.assert_allclose(A @ (d1 - d0), lam**2 * np.linalg.solve(B, A @ q0), rtol=1e-8, atol=1e-12)


def test_singular_and_near_singular_stacks_report_their_condition():
    A = rng.normal(size=(3, 3))
    A[2] = A[0] + A[1]  # rank 2
    _, cond = solve(A, np.ones(3), EXACT)
    assert cond > 1e12
    _, cond = solve(np.zeros((2, 3)), np.ones(2), WMN)
    assert cond == np.inf
    # DLS stays finite on a rank-deficient stack: its matrix is AW⁻¹Aᵀ + λ²I
    qd, cond = solve(np.vstack([A[0], A[0]]), np.ones(2), DLS, damping=0.1)
    assert np.all(np.isfinite(qd)) and cond < 1e4


# --- through scenarios --------------------------------------------------------------------------


def _finite(result):
    return all(np.all(np.isfinite(v)) for v in result.columns.values())


def test_a_singular_start_ends_at_step_0_with_its_condition_and_no_nan():
    """The 2R arm stretched straight down (|ee| = reach 0.5 m): J* has rank 1."""
    sc = ab.preset("initial-2r", start=Start(ee=(0.0, -0.5), guess=(("q1", 0.0), ("q2", 0.0))))
    r = ab.simulate(sc)
    assert r.termination == "singular"
    assert r.summary["condition_at_stop"] > sc.stops.condition_limit
    assert _finite(r)


def test_a_near_singular_stack_ends_at_the_configured_limit():
    """initial-3r-dls 19 s peaks at a condition of 172 (DLS bounds it); a limit of 150 ends it."""
    r = ab.simulate(ab.preset("initial-3r-dls", stops=Stops(condition_limit=150.0)))
    assert r.termination == "singular" and 150.0 < r.summary["condition_at_stop"] < 200.0
    assert r["cond"].max() <= 150.0  # the step that failed is not logged, the ones before are
    assert _finite(r)


@pytest.mark.parametrize("duration", [19.0, 10.0])
def test_the_old_initial_3r_no_longer_completes_with_garbage(duration):
    """The full zero-torque row from the square start (the preset before issue 5): it used to
    'complete' the 19 s run with 229 mm EE error and 1900 rad/s because its condition (≤ 2e5)
    never reached the old 1e6 limit. With the 1e4 default it ends `singular` before the EE
    error reaches 1 mm (measured: 19 s at 3.31 s, 10 s at 1.73 s)."""
    from aerobalance.balancing import ZeroReactionTorque

    square = ab.preset("initial-3r-dls").start.guess
    r = ab.simulate(ab.preset("initial-3r", duration=duration, laws=(ZeroReactionTorque(),), start=Start(guess=square)))
    assert r.termination == "singular"
    assert r.summary["condition_at_stop"] > 1e4
    assert r.summary["ee_max_error"] < 1e-3
    assert _finite(r)


def _cog_error(model, q, bodies):
    return kin.system_cog(model, q, bodies)[0] - q[0]


def test_null_space_secondary_velocity_is_the_momentum_constrained_cog_gradient():
    """The kernel's q̇₀ = −k₀ e ∂ė/∂q̇, e = x_G − x_B of the arm links (thesis ref. [26]), checked by
    central differences of e along momentum-conserving motions (L = 0: v_b = −H_b⁻¹H_m q̇).
    At step 0 of a held end-effector L = 0 and b = 0, so the logged q̇ is exactly (I − A⁺A) q̇₀."""
    k0 = 300.0
    sc = ab.preset(
        "initial-3r-nullspace",
        trajectory=Hold(0.01),
        start=Start(guess=(("q1", 0.3), ("q2", 0.8)), fixed=(("q3", 0.5),)),
        solver=Solver("weighted-min-norm", nullspace_gain=k0),
    )
    r = ab.simulate(sc)
    model, q = sc.model, r.q0
    arm = sc.bodies.cog
    e = _cog_error(model, q, arm)
    assert abs(e) > 0.01  # the start is off the objective's minimum
    H = kin.momentum_matrix(model, q)
    grad = np.zeros(model.n_joints)
    eps = 1e-6
    for j in range(model.n_joints):
        dq = np.zeros(model.n_joints)
        dq[j] = 1.0
        step = np.concatenate([-np.linalg.solve(H[:, :3], H[:, 3:] @ dq), dq])
        grad[j] = (_cog_error(model, q + eps * step, arm) - _cog_error(model, q - eps * step, arm)) / (2 * eps)
    point = model.point(sc.ee_point)
    A, _ = kin.generalized_jacobian(model, q, np.zeros(3), point.body, point.position)
    N = np.eye(model.n_joints) - np.linalg.pinv(A) @ A
    qd0 = np.array([r[f"{j}_vel"][0] for j in model.joint_names])
    np.testing.assert_allclose(qd0, N @ (-k0 * e * grad), rtol=1e-6, atol=1e-12)
    # and it lowers |e| at first order: ė = ∂ė/∂q̇ · q̇ has the sign opposite to e
    assert np.sign(grad @ qd0) == -np.sign(e)


def test_null_space_objective_keeps_the_rows_and_lowers_the_cog_offset():
    """Through a run: with k₀ = 300 the EE rows are tracked as well as without (< 0.2 mm) and the
    arm CoG's RMS horizontal offset from the UAV falls (measured 19 s: 14.3 → 12.4 mm; the peak
    barely moves, 36.7 → 35.8 mm, because near x_ee = 0.25 m no configuration puts it under r_B)."""

    def rms_offset(k0):
        r = ab.simulate(ab.preset("initial-3r-nullspace", solver=Solver("weighted-min-norm", nullspace_gain=k0)))
        assert r.termination == "completed" and r.summary["ee_max_error"] < 2e-4
        e = np.array([_cog_error(r.model, q, r.scenario.bodies.cog) for q in r.q()[::50]])
        return np.sqrt(np.mean(e**2))

    without, with_ns = rms_offset(0.0), rms_offset(300.0)
    print(f"RMS x_G,arm − x_B: {without * 1e3:.1f} mm without, {with_ns * 1e3:.1f} mm with k0 = 300")
    assert with_ns < 0.9 * without


def test_solver_fields_reach_the_kernel():
    """A bad method or a negative damping is a one-line error naming the field."""
    with pytest.raises(ab.model.ModelError, match="solver.method"):
        ab.preset("initial-3r", solver=Solver("pseudo"))
    with pytest.raises(ab.model.ModelError, match="solver.damping"):
        ab.preset("initial-3r", solver=Solver("damped-least-squares", damping=-1.0))
    with pytest.raises(ab.model.ModelError, match="exact"):
        ab.simulate(ab.preset("initial-2r", model=uam("3r", "fixed-battery"), start=Start(fixed=(("q3", 1.0),))))
