"""Cross-checks of kinematics, momentum and inverse dynamics against Pinocchio and MuJoCo (issue 8).

Every preset model, a hand-made tree (branches, a prismatic joint in the middle of a chain and
one on another prismatic joint, a fixed body in the middle of a chain, CoG y offsets, non-zero
joint angles, a massless body and a point mass) and two seeded random trees, all three listed
not depth first, are evaluated on seeded random states. Errors are relative to the larger
magnitude compared.

MuJoCo needs a floor of ``mjcf.MIN_VALUE`` on moving bodies' mass and inertia, so MuJoCo is
compared exactly with our algorithms run on ``mjcf.regularized(model)`` (the model it was given);
a separate test bounds what the floor changes.
"""

from __future__ import annotations

import math
from functools import cache

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from aerobalance import dynamics, kinematics
from aerobalance.model import Base, Body, Joint, Model, Point, uam
from aerobalance.validation import mjcf
from aerobalance.validation.pinocchio_model import to_pinocchio

TOL = 1e-10  # engines against each other (exact algorithms, round-off only)
FD_TOL = 1e-8  # central differences, eps = 1e-6: truncation O(eps²), round-off O(1e-16/eps)
FD_EPS = 1e-6
N_STATES = 8

PRESETS = [
    (arm, mech) for arm in ("2r", "3r") for mech in ("fixed-battery", "slider", "pendulum", "wheel", "arm-on-slider")
]
PRESETS.append(("2r", "dual-arm"))


def _branchy_tree() -> Model:
    """Hand-made tree exercising every feature; listed breadth first, so the engines permute it."""
    rev, pri, fix = "revolute", "prismatic", "fixed"
    bodies = [
        Body("a", "uav", Joint(rev, (0.05, -0.02), 0.3, "qa"), 0.7, 0.01, (0.1, 0.03)),
        Body("wheel", "uav", Joint(rev, (0.0, 0.0), 0.0, "qw"), 0.0, 0.01),  # massless
        Body("s2", "uav", Joint(pri, (-0.1, -0.05), 2.0, "qs2"), 0.6, 0.003, (0.0, 0.02)),
        Body("plate", "uav", Joint(fix, (0.0, 0.04), 0.2), 0.8, 0.004, (0.01, -0.01)),
        Body("s", "a", Joint(pri, (0.2, 0.01), -0.4, "qs"), 0.4, 0.002, (0.02, -0.015)),
        Body("bob", "s2", Joint(rev, (0.03, 0.0), -1.2, "qb"), 0.5, 0.0, (0.15, 0.0)),  # point mass
        Body("f", "s", Joint(fix, (0.05, 0.02), 0.7), 0.3, 0.001, (0.01, 0.02)),
        Body("ss", "s", Joint(pri, (0.0, 0.0), 0.9, "qss"), 0.2, 0.0005, (0.01, 0.0)),
        Body("c", "f", Joint(rev, (0.1, -0.03), 1.1, "qc"), 0.25, 0.0015, (0.08, 0.01)),
    ]
    points = (Point("ee", "c", (0.18, 0.02)), Point("tool", "f", (0.03, -0.01)), Point("tip", "bob", (0.15, 0.0)))
    return Model("branchy", Base("uav", 3.0, 0.2), tuple(bodies), points)


def _random_tree(seed: int, n_bodies: int = 8) -> Model:
    """A random tree: random parents, joint types, placements, masses, CoGs."""
    rng = np.random.default_rng(seed)
    bodies, names = [], ["uav"]
    for i in range(n_bodies):
        kind = ("revolute", "prismatic", "fixed")[rng.choice(3, p=(0.5, 0.3, 0.2))]
        joint = Joint(
            kind,
            tuple(rng.uniform(-0.2, 0.2, 2)),
            float(rng.uniform(-math.pi, math.pi)),
            None if kind == "fixed" else f"j{i}",
        )
        bodies.append(
            Body(
                f"b{i}",
                names[rng.integers(len(names))],
                joint,
                float(rng.uniform(0.1, 1.0)),
                float(rng.uniform(1e-3, 2e-2)),
                tuple(rng.uniform(-0.1, 0.1, 2)),
            )
        )
        names.append(f"b{i}")
    points = (Point("ee", names[-1], (0.1, -0.05)), Point("p1", names[3], (-0.02, 0.07)))
    return Model(f"random-{seed}", Base("uav", 2.5, 0.15), tuple(bodies), points)


CASES = {f"{a}-{m}": (lambda a=a, m=m: uam(a, m)) for a, m in PRESETS}
CASES["branchy"] = _branchy_tree
CASES["random-3"] = lambda: _random_tree(3)
CASES["random-11"] = lambda: _random_tree(11)  # has a slider on a fixed body


@cache
def engines(case: str):
    """(model, regularized model, Pinocchio model, its Data, MjModel, MjData, qpos indices)."""
    model = CASES[case]()
    pinm = to_pinocchio(model)
    mjm = mjcf.to_mujoco(model)
    return (
        model,
        mjcf.regularized(model),
        pinm,
        pinm.model.createData(),
        mjm,
        mujoco.MjData(mjm),
        mjcf.joint_qpos_indices(model, mjm),
    )


def states(model: Model, seed: int):
    """N_STATES random (q, qd, qdd): base anywhere in ±2 m, every angle in ±π, slides in ±0.3 m."""
    rng = np.random.default_rng(seed)
    kinds = [b.joint.type for b in model.moving_bodies]
    for _ in range(N_STATES):
        q = np.concatenate(
            [
                rng.uniform(-2, 2, 2),
                [rng.uniform(-math.pi, math.pi)],
                [rng.uniform(-0.3, 0.3) if k == "prismatic" else rng.uniform(-math.pi, math.pi) for k in kinds],
            ]
        )
        yield q, rng.normal(size=q.size), rng.normal(size=q.size)


def assert_close(actual, expected, tol=TOL, what=""):
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    assert actual.shape == expected.shape, what
    scale = max(np.abs(actual).max(initial=0.0), np.abs(expected).max(initial=0.0), 1e-300)
    err = np.abs(actual - expected).max(initial=0.0) / scale
    assert err <= tol, f"{what}: relative error {err:.2e} > {tol:.0e}"


def all_bodies(model: Model):
    """(name, mass kg, inertia kg·m², CoG in the body frame m) of every body, the UAV first."""
    return [(model.base.name, model.base.mass, model.base.inertia, (0.0, 0.0))] + [
        (b.name, b.mass, b.inertia, b.com) for b in model.bodies
    ]


def angle_jacobian(model: Model, name: str) -> np.ndarray:
    """∂θ/∂q (3 + n) of a body's angle: 1 for φ and for every revolute joint up to the UAV."""
    J = np.zeros(3 + model.n_joints)
    J[2] = 1.0
    while name != model.base.name:
        b = model.body(name)
        if b.joint.type == "revolute":
            J[3 + model.joint_index(b.joint.name)] = 1.0
        name = b.parent
    return J


def our_mass_matrix(model: Model, q, bodies=None) -> np.ndarray:
    """M(q) = Σ m_i J_ciᵀ J_ci + I_i J_θiᵀ J_θi from our CoG Jacobians (over ``bodies``, default all)."""
    M = np.zeros((q.size, q.size))
    for name, m, inertia, com in all_bodies(model):
        if bodies is not None and name not in bodies:
            continue
        J = kinematics.point_jacobian(model, q, name, com)
        Jt = angle_jacobian(model, name)
        M += m * J.T @ J + inertia * np.outer(Jt, Jt)
    return M


def our_rnea(model: Model, q, qd, qdd, forces=None) -> np.ndarray:
    """Generalized forces on (x, y, φ, q_m): our ``base`` rows, then ``tau``."""
    out = dynamics.inverse_dynamics(model, q, qd, qdd, forces=forces)
    return np.concatenate([out["base"], out["tau"]])


def to_pin(pinm, x) -> np.ndarray:
    """Our q, qd or qdd in Pinocchio's (depth-first) order; ``out[pinm.idx]`` maps back."""
    out = np.empty_like(x)
    out[pinm.idx] = x
    return out


def pin_mass_matrix(pinm, pind, q) -> np.ndarray:
    """pin.crba in our order, symmetrized: Pinocchio fills only the upper triangle."""
    M = pin.crba(pinm.model, pind, to_pin(pinm, q))
    return (np.triu(M) + np.triu(M, 1).T)[np.ix_(pinm.idx, pinm.idx)]


def pin_rnea(pinm, pind, q, qd, qdd, fext=None) -> np.ndarray:
    """pin.rnea in our order (``fext`` from :func:`pin_point_force`)."""
    args = [to_pin(pinm, x) for x in (q, qd, qdd)] + ([] if fext is None else [fext])
    return pin.rnea(pinm.model, pind, *args)[pinm.idx]


def pin_point_force(pinm, pind, q, point: str, r, F):
    """Pinocchio's fext for a world force F (N) at world point r (m) on a named point's body.

    Pinocchio wants each joint's external force in that joint's local frame, at its origin.
    """
    pin.forwardKinematics(pinm.model, pind, to_pin(pinm, q))
    jid = pinm.model.frames[pinm.point_frames[point]].parentJoint
    oMi = pind.oMi[jid]
    f_loc = oMi.rotation.T @ np.array([F[0], F[1], 0.0])
    r_loc = oMi.actInv(np.array([r[0], r[1], 0.0]))
    fext = pin.StdVec_Force()
    for j in range(pinm.model.njoints):
        fext.append(pin.Force(f_loc, np.cross(r_loc, f_loc)) if j == jid else pin.Force.Zero())
    return fext


def mj_set(mjm, mjd, idx, q, qd=None, qdd=None):
    """Put our state into MuJoCo's vectors (through the qpos permutation) and run mj_forward."""
    mjd.qpos[idx] = q
    mjd.qvel[idx] = 0.0 if qd is None else qd
    mujoco.mj_forward(mjm, mjd)
    if qdd is not None:  # after mj_forward, which overwrites qacc
        mjd.qacc[idx] = qdd


def seed_of(case: str) -> int:
    return list(CASES).index(case)


# --------------------------------------------------------------------------------------
# the generated engine models themselves
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES)
def test_generated_models_match_the_tree(case):
    model, reg, pinm, _, mjm, mjd, idx = engines(case)
    n = 3 + model.n_joints
    assert pinm.model.nq == pinm.model.nv == mjm.nq == mjm.nv == mjm.nu == n
    assert sorted(idx) == sorted(pinm.idx) == list(range(n))
    assert mjm.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4 and mjm.opt.timestep == 5e-4
    assert np.array_equal(mjm.opt.gravity, [0.0, -model.gravity, 0.0])
    assert mjm.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert math.isclose(pinm.model.gravity.linear[1], -model.gravity)
    # actuators act on our coordinates in q order: ctrl = generalized forces
    u = np.arange(1.0, n + 1.0)
    mjd.ctrl[:] = u
    mj_set(mjm, mjd, idx, np.zeros(n))
    assert_close(mjd.qfrc_actuator[idx], u, what="ctrl -> qfrc_actuator")
    mjd.ctrl[:] = 0.0
    # masses: MuJoCo's are the regularized model's, Pinocchio's the model's
    for name, m, inertia, com in all_bodies(reg):
        b = mjm.body(name)
        assert b.mass[0] == m and np.array_equal(b.inertia, [inertia] * 3)
        assert np.array_equal(b.ipos, [com[0], com[1], 0.0])
    assert math.isclose(sum(inertia.mass for inertia in pinm.model.inertias), model.total_mass)
    assert mjm.body(model.base.name).subtreemass[0] == pytest.approx(reg.total_mass, rel=1e-15)


@pytest.mark.parametrize("arm, mech", PRESETS)
def test_presets_have_identity_coordinate_order(arm, mech):
    _, _, pinm, _, _, _, idx = engines(f"{arm}-{mech}")
    assert np.array_equal(idx, np.arange(idx.size)) and np.array_equal(pinm.idx, idx)


def test_breadth_first_tree_is_permuted_and_mjcf_is_deterministic():
    """Both engines number joints depth first, so they agree with each other, not with our q."""
    model, _, pinm, *_, idx = engines("branchy")
    assert not np.array_equal(idx, np.arange(idx.size)) and np.array_equal(pinm.idx, idx)
    assert mjcf.to_mjcf(model) == mjcf.to_mjcf(CASES["branchy"]())


def test_mjcf_options_and_bad_arguments():
    model = uam("2r", "wheel")
    mjm = mjcf.to_mujoco(model, timestep=1e-3, integrator="Euler")
    assert mjm.opt.timestep == 1e-3 and mjm.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    with pytest.raises(ValueError, match="integrator"):
        mjcf.to_mjcf(model, integrator="rk4")
    with pytest.raises(ValueError, match="timestep"):
        mjcf.to_mjcf(model, timestep=0.0)
    clash = model.with_body("wheel", joint=Joint("revolute", name="uav_roll"))
    with pytest.raises(ValueError, match="uav_roll"):
        mjcf.to_mjcf(clash)
    with pytest.raises(ValueError, match="uav_roll"):
        to_pinocchio(clash)


# --------------------------------------------------------------------------------------
# kinematics: positions, CoG, Jacobians
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES)
def test_positions_and_cog(case):
    model, reg, pinm, pind, mjm, mjd, idx = engines(case)
    for q, _, _ in states(model, seed_of(case)):
        theta, p, c = kinematics.frames(model, q)
        pin.framesForwardKinematics(pinm.model, pind, to_pin(pinm, q))
        mj_set(mjm, mjd, idx, q)
        for i, (name, *_rest) in enumerate(all_bodies(model)):
            oMf = pind.oMf[pinm.body_frames[name]]
            assert_close(oMf.translation, [p[i, 0], p[i, 1], 0.0], what=f"pin frame {name}")
            assert_close(oMf.rotation, pin.utils.rotate("z", theta[i]), what=f"pin angle {name}")
            bid = mjm.body(name).id
            assert_close(mjd.xpos[bid], [p[i, 0], p[i, 1], 0.0], what=f"mj frame {name}")
            assert_close(mjd.xipos[bid], [c[i, 0], c[i, 1], 0.0], what=f"mj CoG {name}")
        for pt in model.points:
            r = kinematics.point_position(model, q, pt.body, pt.position)
            assert_close(pind.oMf[pinm.point_frames[pt.name]].translation[:2], r, what=pt.name)
            assert_close(mjd.site_xpos[mjm.site(pt.name).id][:2], r, what=pt.name)
        cog = kinematics.system_cog(model, q)
        assert_close(pin.centerOfMass(pinm.model, pind, to_pin(pinm, q)), [*cog, 0.0], what="pin system CoG")
        assert_close(
            mjd.subtree_com[mjm.body(model.base.name).id][:2], kinematics.system_cog(reg, q), what="mj system CoG"
        )


@pytest.mark.parametrize("case", CASES)
def test_point_jacobians(case):
    model, _, pinm, pind, mjm, mjd, idx = engines(case)
    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    jacp, jacr = np.zeros((3, mjm.nv)), np.zeros((3, mjm.nv))
    # every named point and every body CoG
    targets = [(pt.name, pt.body, pt.position) for pt in model.points] + [
        (f"CoG {name}", name, com) for name, _, _, com in all_bodies(model)
    ]
    for q, _, _ in states(model, seed_of(case)):
        pin.computeJointJacobians(pinm.model, pind, to_pin(pinm, q))
        pin.updateFramePlacements(pinm.model, pind)
        mj_set(mjm, mjd, idx, q)
        for what, body, local in targets:
            J = kinematics.point_jacobian(model, q, body, local)
            frame = pinm.model.frames[pinm.body_frames[body]]
            place = frame.placement * pin.SE3(np.eye(3), np.array([local[0], local[1], 0.0]))
            Jp = pin.getFrameJacobian(pinm.model, pind, frame.parentJoint, place, lwa)[:, pinm.idx]
            assert_close(J, Jp[:2], what=f"pin {what}")
            # planar: no out-of-plane motion, and the angular row is the angle Jacobian
            assert_close(Jp[2:5], np.zeros((3, q.size)), what=f"pin planarity {what}")
            assert_close(Jp[5], angle_jacobian(model, body), what=f"pin angle Jacobian {what}")
            r = kinematics.point_position(model, q, body, local)
            mujoco.mj_jac(mjm, mjd, jacp, jacr, np.array([r[0], r[1], 0.0]), mjm.body(body).id)
            assert_close(J, jacp[:2, idx], what=f"mj {what}")
            assert_close(jacr[2, idx], angle_jacobian(model, body), what=f"mj angle Jacobian {what}")
        # the end-effector through its own Pinocchio frame too
        Jee = pin.getFrameJacobian(pinm.model, pind, pinm.point_frames["ee"], lwa)[:, pinm.idx]
        ee = model.point("ee")
        assert_close(kinematics.point_jacobian(model, q, ee.body, ee.position), Jee[:2], what="pin ee")


@pytest.mark.parametrize("case", CASES)
def test_point_jacobian_finite_differences(case):
    model = engines(case)[0]
    for q, _, _ in states(model, seed_of(case)):
        for pt in model.points:
            J = kinematics.point_jacobian(model, q, pt.body, pt.position)
            Jfd = np.empty_like(J)
            for k in range(q.size):
                dq = np.zeros(q.size)
                dq[k] = FD_EPS
                rp = kinematics.point_position(model, q + dq, pt.body, pt.position)
                rm = kinematics.point_position(model, q - dq, pt.body, pt.position)
                Jfd[:, k] = (rp - rm) / (2 * FD_EPS)
            assert_close(J, Jfd, FD_TOL, what=f"FD Jacobian {pt.name}")


# --------------------------------------------------------------------------------------
# mass matrix and momentum
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES)
def test_mass_matrix(case):
    model, reg, pinm, pind, mjm, mjd, idx = engines(case)
    Mmj = np.zeros((mjm.nv, mjm.nv))
    for q, _, _ in states(model, seed_of(case)):
        M = our_mass_matrix(model, q)
        assert_close(M, pin_mass_matrix(pinm, pind, q), what="pin.crba")
        mj_set(mjm, mjd, idx, q)
        mujoco.mj_fullM(mjm, mjd, Mmj)
        assert_close(our_mass_matrix(reg, q), Mmj[np.ix_(idx, idx)], what="mj_fullM")


@pytest.mark.parametrize("case", CASES)
def test_momentum_matrix(case):
    """H about the UAV CoG = the base rows of M(q).

    Identity: the base coordinates are world x_B, y_B and φ, a rotation about r_B, so
    ∂ṙ_ci/∂ẋ_B = e_x, ∂ṙ_ci/∂ẏ_B = e_y, ∂ṙ_ci/∂ω = S(c_i − r_B), ∂θ̇_i/∂ω = 1, and the generalized
    momenta ∂T/∂v_b = (M q̇)_base are exactly P_x, P_y and K about r_B.
    Pinocchio's centroidal map gives K about the system CoG r_G (world axes):
    K_B = K_G + (r_G − r_B) × P.
    """
    model, _, pinm, pind, *_ = engines(case)
    for q, qd, _ in states(model, seed_of(case)):
        H = kinematics.momentum_matrix(model, q)
        assert_close(H, our_mass_matrix(model, q)[:3], what="H vs our M base rows")
        assert_close(H, pin_mass_matrix(pinm, pind, q)[:3], what="H vs pin.crba base rows")
        Ag = pin.computeCentroidalMap(pinm.model, pind, to_pin(pinm, q))[:, pinm.idx]
        d = pind.com[0][:2] - q[:2]
        KB = Ag[5] + d[0] * Ag[1] - d[1] * Ag[0]
        assert_close(H, np.vstack([Ag[0], Ag[1], KB]), what="H vs pin centroidal map")
        assert_close(Ag[2:5], np.zeros((3, q.size)), what="centroidal map planarity")
        assert_close(kinematics.momentum(model, q, qd), H @ qd, what="momentum()")
        # a body set (study §3.2): the arm side, and every subtree
        sets = [[b.name for b in model.bodies]] + [model.subtree(b.name) for b in model.bodies]
        for names in sets:
            assert_close(
                kinematics.momentum_matrix(model, q, names), our_mass_matrix(model, q, names)[:3], what=f"H of {names}"
            )


@pytest.mark.parametrize("case", CASES)
def test_momentum_matrix_finite_differences(case):
    """H q̇ against P = Σ m_i ċ_i, K = Σ I_i θ̇_i + m_i (c_i − r_B) × ċ_i (ċ, θ̇ by central differences)."""
    model = engines(case)[0]
    mass = np.array([m for _, m, _, _ in all_bodies(model)])
    inertia = np.array([i for _, _, i, _ in all_bodies(model)])
    for q, qd, _ in states(model, seed_of(case)):
        th_p, _, c_p = kinematics.frames(model, q + FD_EPS * qd)
        th_m, _, c_m = kinematics.frames(model, q - FD_EPS * qd)
        _, p, c = kinematics.frames(model, q)
        cd = (c_p - c_m) / (2 * FD_EPS)
        thd = (th_p - th_m) / (2 * FD_EPS)
        rel = c - p[0]
        P = mass @ cd
        K = inertia @ thd + mass @ (rel[:, 0] * cd[:, 1] - rel[:, 1] * cd[:, 0])
        assert_close(kinematics.momentum_matrix(model, q) @ qd, [*P, K], FD_TOL, what="FD momentum")


# --------------------------------------------------------------------------------------
# inverse dynamics
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES)
def test_inverse_dynamics(case):
    """``base`` is the generalized force on (x_B, y_B, φ): force in world axes and moment about r_B.

    That is what Pinocchio's and MuJoCo's base rows are (their base coordinates are ours), so
    all rows are compared directly.
    """
    model, reg, pinm, pind, mjm, mjd, idx = engines(case)
    for q, qd, qdd in states(model, seed_of(case)):
        tau = our_rnea(model, q, qd, qdd)
        assert_close(tau, pin_rnea(pinm, pind, q, qd, qdd), what="pin.rnea")
        mj_set(mjm, mjd, idx, q, qd, qdd)
        mujoco.mj_inverse(mjm, mjd)
        assert_close(our_rnea(reg, q, qd, qdd), mjd.qfrc_inverse[idx], what="mj_inverse")
        # Lagrange form: τ(q̈) − τ(0) = M q̈
        assert_close(
            tau - our_rnea(model, q, qd, 0 * qdd), our_mass_matrix(model, q) @ qdd, what="RNEA linear in qdd with M"
        )


@pytest.mark.parametrize("case", CASES)
def test_forward_dynamics(case):
    """q̈ from generalized forces against Pinocchio's ABA and MuJoCo's mj_forward (ctrl on our
    coordinates), and the identity ID(q, q̇, FD(q, q̇, Q)) = Q, also with an external point force."""
    model, reg, pinm, pind, mjm, mjd, idx = engines(case)
    rng = np.random.default_rng(200 + seed_of(case))
    for q, qd, _ in states(model, seed_of(case)):
        Q = rng.normal(size=q.size) * 5.0
        qdd = dynamics.forward_dynamics(model, q, qd, Q)
        args = [to_pin(pinm, x) for x in (q, qd, Q)]
        assert_close(qdd, pin.aba(pinm.model, pind, *args)[pinm.idx], tol=1e-9, what="pin.aba")
        assert_close(our_rnea(model, q, qd, qdd), Q, what="ID(FD(Q)) = Q")
        mjd.ctrl[:] = Q
        mj_set(mjm, mjd, idx, q, qd)
        assert_close(dynamics.forward_dynamics(reg, q, qd, Q), mjd.qacc[idx], tol=1e-9, what="mj_forward qacc")
        pt = model.points[rng.integers(len(model.points))]
        r = kinematics.point_position(model, q, pt.body, pt.position)
        force = [(pt.body, r, rng.normal(size=2) * 10.0)]
        qdd = dynamics.forward_dynamics(model, q, qd, Q, forces=force)
        assert_close(our_rnea(model, q, qd, qdd, forces=force), Q, what="ID(FD(Q, F), F) = Q")
    mjd.ctrl[:] = 0.0


@pytest.mark.parametrize("case", CASES)
def test_gravity_terms(case):
    """At q̇ = q̈ = 0 RNEA is the gravity vector g(q) = g Σ m_i ∂c_iy/∂q."""
    model, _, pinm, pind, *_ = engines(case)
    zero = np.zeros(3 + model.n_joints)
    for q, _, _ in states(model, seed_of(case)):
        tau = our_rnea(model, q, zero, zero)
        gpin = pin.computeGeneralizedGravity(pinm.model, pind, to_pin(pinm, q))[pinm.idx]
        assert_close(tau, gpin, what="pin gravity")
        grav = sum(
            m * model.gravity * kinematics.point_jacobian(model, q, name, com)[1]
            for name, m, _, com in all_bodies(model)
        )
        assert_close(tau, grav, what="g Σ m J_y")


@pytest.mark.parametrize("case", CASES)
def test_external_forces(case):
    """A world force F at a body point: ours against pin.rnea(fext) and τ(0) − Jᵀ F (MuJoCo's Jᵀ F)."""
    model, reg, pinm, pind, mjm, mjd, idx = engines(case)
    rng = np.random.default_rng(100 + seed_of(case))
    for q, qd, qdd in states(model, seed_of(case)):
        pt = model.points[rng.integers(len(model.points))]
        F = rng.normal(size=2) * 10.0
        r = kinematics.point_position(model, q, pt.body, pt.position)
        tau = our_rnea(model, q, qd, qdd, forces=[(pt.body, r, F)])
        fext = pin_point_force(pinm, pind, q, pt.name, r, F)
        assert_close(tau, pin_rnea(pinm, pind, q, qd, qdd, fext), what="pin.rnea fext")
        mj_set(mjm, mjd, idx, q, qd, qdd)
        mujoco.mj_inverse(mjm, mjd)
        jtf = np.zeros(mjm.nv)
        mujoco.mj_applyFT(
            mjm, mjd, np.array([F[0], F[1], 0.0]), np.zeros(3), np.array([r[0], r[1], 0.0]), mjm.body(pt.body).id, jtf
        )
        assert_close(
            our_rnea(reg, q, qd, qdd, forces=[(pt.body, r, F)]), (mjd.qfrc_inverse - jtf)[idx], what="mj_inverse − Jᵀ F"
        )


@pytest.mark.parametrize("case", CASES)
def test_reactions(case):
    """``reaction`` of every subtree hanging from a moving joint against Pinocchio's joint force.

    After RNEA, Pinocchio's ``data.f[j]`` is the spatial force the parent exerts on joint j's
    subtree (local frame, at the joint origin): the subtree's reaction on its parent is its
    opposite, here moved to r_B in world axes. A force on the end-effector is included, and the
    reaction of everything but the UAV closes the UAV's own balance: base = own wrench − reaction.
    """
    model, _, pinm, pind, *_ = engines(case)
    rng = np.random.default_rng(200 + seed_of(case))
    ee = model.point("ee")
    for q, qd, qdd in states(model, seed_of(case)):
        r = kinematics.point_position(model, q, ee.body, ee.position)
        F = rng.normal(size=2) * 10.0
        forces = [(ee.body, r, F)]
        fext = pin_point_force(pinm, pind, q, "ee", r, F)
        pin_rnea(pinm, pind, q, qd, qdd, fext)  # fills pind.f
        for b in model.moving_bodies:
            jid = pinm.model.getJointId(b.joint.name)
            oMj, f = pind.oMi[jid], pind.f[jid]
            force = oMj.rotation @ f.linear
            arm = oMj.translation - np.array([q[0], q[1], 0.0])
            moment = (oMj.rotation @ f.angular + np.cross(arm, force))[2]
            out = dynamics.inverse_dynamics(model, q, qd, qdd, forces=forces, bodies=model.subtree(b.name))
            assert_close(out["reaction"], -np.array([force[0], force[1], moment]), what=f"reaction {b.name}")
        out = dynamics.inverse_dynamics(model, q, qd, qdd, forces=forces)
        m0, i0 = model.base.mass, model.base.inertia
        own = [m0 * qdd[0], m0 * (qdd[1] + model.gravity), i0 * qdd[2]]
        assert_close(out["base"], own - out["reaction"], what="UAV balance")


@pytest.mark.parametrize("case", CASES)
def test_base_wrench_is_momentum_rate(case):
    """study eqs 2.2.10–2.2.14 against RNEA: base = (Ṗ_x, Ṗ_y + M g, K̇_B + v_B × P + M g d_x).

    K about the moving point r_B changes by the applied moment minus v_B × P; d = r_G − r_B.
    L̇ by central differences along q(t) = q + t q̇ + t²/2 q̈, q̇(t) = q̇ + t q̈.
    """
    model = engines(case)[0]
    h = 1e-5  # error O(h²) (truncation) + O(1e-16/h) (round-off)
    for q, qd, qdd in states(model, seed_of(case)):

        def L(t, q=q, qd=qd, qdd=qdd):
            return kinematics.momentum(model, q + t * qd + 0.5 * t * t * qdd, qd + t * qdd)

        Ldot = (L(h) - L(-h)) / (2 * h)
        P = kinematics.momentum(model, q, qd)[:2]
        Mg = model.total_mass * model.gravity
        dx = kinematics.system_cog(model, q)[0] - q[0]
        expected = [Ldot[0], Ldot[1] + Mg, Ldot[2] + qd[0] * P[1] - qd[1] * P[0] + Mg * dx]
        assert_close(
            dynamics.inverse_dynamics(model, q, qd, qdd)["base"], expected, FD_TOL, what="base vs momentum rate"
        )


def test_regularization_changes_little():
    """MuJoCo's mass floor: only massless or zero-inertia moving bodies change (to MIN_VALUE), and
    M and RNEA by at most 10·MIN_VALUE relative, the accuracy of the MuJoCo checks on the real model."""
    for case in CASES:
        model, reg, *_ = engines(case)
        changed = [b.name for b, r in zip(model.bodies, reg.bodies) if b != r]
        expected = [b.name for b in model.moving_bodies if min(b.mass, b.inertia) < mjcf.MIN_VALUE]
        assert changed == expected, case
        for q, qd, qdd in states(model, seed_of(case)):
            assert_close(
                our_rnea(reg, q, qd, qdd),
                our_rnea(model, q, qd, qdd),
                10 * mjcf.MIN_VALUE,
                what=f"{case} regularized RNEA",
            )
            assert_close(
                our_mass_matrix(reg, q), our_mass_matrix(model, q), 10 * mjcf.MIN_VALUE, what=f"{case} regularized M"
            )
