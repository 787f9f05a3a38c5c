"""Load picking (study §5, study §5.1; issue 7): trajectory, contact, payload force, momentum
bookkeeping, and the study's comparisons R25–R31 as direction-of-effect tests.

Measured values quoted in comments come from these runs (Δt = 1 ms, docs/assumptions.md defaults, the
``pick/<config>`` presets); ``-s`` prints the ratios. Where ours departs from the study the test
states what ours does and docs/payload.md gives the cause.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.signal import savgol_filter

import aerobalance as ab
from aerobalance import cli
from aerobalance import kinematics as kin
from aerobalance.balancing import StaticSlider
from aerobalance.model import ModelError
from aerobalance.payload import PICK_CONFIGS, pick_name, run_picks
from aerobalance.scenario import Payload
from aerobalance.trajectories import trajectory_from_dict
from aerobalance.trajectories.picking import DEFAULT_LIFT_RISE, Picking

ROUND_OFF = 1e-12  # rad: states of order 0.1–1 carry ~1e-16 per step over ~2e4 steps


@pytest.fixture(scope="module")
def picks():
    return {r.scenario.name.removeprefix("pick/"): r for r in run_picks()}


def _completed(picks, name):
    r = picks[name]
    assert r.termination == "completed", f"pick/{name} ends {r.termination} at {r.t[-1]:.2f} s"
    return r


def _max_roll(r):
    return float(np.abs(r["roll"]).max())


# --- the trajectory (study §5.2) -------------------------------------------------------------------


def test_picking_path_is_c2_rest_to_rest_and_lifts_by_the_spring_stretch():
    tr = Picking()
    grid = np.arange(0.0, 21.0, 1e-4)
    pos, vel, acc = tr.sample(grid)
    # finite differences of position and velocity give velocity and acceleration (scale 1e-2)
    assert np.abs(np.gradient(pos, grid, axis=0) - vel).max() < 1e-8
    assert np.abs(np.gradient(vel, grid, axis=0) - acc).max() < 2e-6
    # C²: one-sided values at the joins agree (jerk ≤ 0.011 m/s³ moves acc by ≤ 1.1e-13 in 1e-11 s)
    for tj in (tr.grasp_time, tr.lift_time, tr.total_time):
        a, b = tr.sample([tj - 1e-11, tj + 1e-11])[2]
        assert np.abs(a - b).max() < 1e-10, tj
    p, v, a = tr.sample([0.0, tr.grasp_time, tr.lift_time, tr.total_time, 21.0])
    assert np.allclose(p[1], tr.approach, atol=1e-15) and np.abs(v[[0, 1, 3, 4]]).max() < 1e-15
    assert np.abs(a[[0, 1, 3, 4]]).max() < 1e-13
    assert np.abs(p[3]).max() < 1e-15 and np.abs(p[4]).max() < 1e-15  # retreat = 1: back at the start
    assert p[2, 1] - p[1, 1] == pytest.approx(DEFAULT_LIFT_RISE, rel=1e-12)
    assert DEFAULT_LIFT_RISE == pytest.approx(0.5 * 9.81 / 1000.0)
    # the retreat never reverses along the line; the slow piece is slow (study: "very slow")
    u = -np.asarray(tr.approach) / math.hypot(*tr.approach)
    after = grid > tr.grasp_time
    assert (vel[after] @ u).min() > -1e-15
    slow = after & (grid <= tr.lift_time)
    assert np.abs(acc[slow]).max() < 0.15 * np.abs(acc[grid > tr.lift_time]).max()
    assert trajectory_from_dict(tr.to_dict()) == tr


@pytest.mark.parametrize(
    "changes, field",
    [
        (dict(lift_time=8.0), "trajectory.lift_time"),
        (dict(lift_time=20.5), "trajectory.lift_time"),
        (dict(approach=(0.06, 0.01)), "trajectory.approach"),
        (dict(lift_rise=0.05), "trajectory.lift_rise"),
        (dict(retreat=0.2), "trajectory.lift_time"),  # the fast quintic would overshoot and reverse
        (dict(total_time=-1.0), "trajectory.total_time"),
    ],
)
def test_bad_picking_parameters_name_the_field(changes, field):
    with pytest.raises(ModelError, match=field.replace(".", r"\.")):
        Picking(**changes)


# --- presets ----------------------------------------------------------------------------------------


def test_every_pick_preset_is_its_base_with_the_picking_task():
    for config in PICK_CONFIGS:
        s, base = ab.preset(pick_name(config)), ab.preset(config)
        assert s.trajectory == Picking() and s.payload == Payload()
        assert s.payload.grasp_time == s.trajectory.grasp_time
        assert s.model == base.model and s.solver == base.solver
        # the same laws, static batteries switched to balance the held load as well
        assert s.laws == tuple(
            dataclasses.replace(law, payload=True) if isinstance(law, StaticSlider) else law for law in base.laws
        )
        assert s.run_duration == 20.0
    with pytest.raises(ModelError, match="config"):
        run_picks(["no-such-config"])


# --- contact and payload force (study eqs 5.1.1–5.1.2) -------------------------------------------------


def test_payload_rests_on_the_spring_until_the_grasp(picks):
    for name, r in picks.items():
        before = r.t < r.scenario.payload.grasp_time
        m, g = r.scenario.payload.mass, r.model.gravity
        assert np.all(r["contact_force"][before] == m * g), name
        assert np.all(r["payload_fx"][before] == 0) and np.all(r["payload_fy"][before] == 0), name


def test_grasp_is_smooth_and_contact_falls_to_zero_at_lift_off_and_stays(picks):
    for name in ("sliding-battery", "dynamic-sliding-battery", "arm-on-slider", "arm-on-slider-3r", "initial-2r"):
        r = _completed(picks, name)
        t, contact = r.t, r["contact_force"]
        grasp = int(round(r.scenario.payload.grasp_time / r.scenario.dt))
        # y_s is set from the desired grasp point: the payload is in equilibrium there; the
        # end-effector's tracking error (≤ 0.04 mm) times k_s is what is left (measured ≤ 0.02 N)
        assert abs(r["payload_fy"][grasp]) < 0.05, name
        first_zero = grasp + int(np.argmax(contact[grasp:] <= 0))
        assert np.all(contact[grasp:first_zero] > 0) and np.all(contact[first_zero:] == 0), name
        # summary: the first step from the grasp on without contact
        assert r.summary["lift_off_time"] == t[first_zero], name
        # the study's ≈ 14.95 s; ours equals the path's lift_time to the tracking error (10 ms)
        assert abs(r.summary["lift_off_time"] - 14.95) <= 0.015, name


def test_payload_force_is_weight_minus_inertia_plus_contact(picks):
    """F = m_l (g⃗ − a_e) + F_con with a_e the backward difference of the end-effector velocity
    at the previous step, v_e = J(q) q̇ from the logged state (the kernel's inline formula)."""
    r = picks["arm-on-slider"]
    model, dt = r.model, r.scenario.dt
    m, g = r.scenario.payload.mass, model.gravity
    point = model.point("ee")
    q, qd = r.q(), r.qd()
    grasp = int(round(r.scenario.payload.grasp_time / dt))
    steps = np.arange(grasp + 2, len(r.t), 37)
    v = {
        k: kin.point_jacobian(model, q[k], point.body, point.position) @ qd[k]
        for k in sorted(set(steps - 1) | set(steps - 2))
    }
    acc_des = Picking().sample(r.t)[2]
    for k in steps:
        a = (v[k - 1] - v[k - 2]) / dt
        assert r["payload_fx"][k] == pytest.approx(-m * a[0], abs=1e-9)
        assert r["payload_fy"][k] == pytest.approx(m * (-g - a[1]) + r["contact_force"][k], abs=1e-9)
        # and the end-effector accelerates as its path says (lag 1.5 steps, jerk ≤ 0.011 m/s³)
        assert np.abs(a - acc_des[k]).max() < 1e-4
    # after lift-off it carries the whole payload: |F_y| = m_l (g + ÿ_e), about m_l g = 4.905 N
    off = r.t > r.summary["lift_off_time"]
    assert np.abs(-r["payload_fy"][off] - m * (g + acc_des[off, 1])).max() < 1e-4


@pytest.mark.parametrize("name, gravity", [("arm-on-slider", True), ("initial-3r", False)])
def test_zero_torque_target_takes_the_payload_moment_only_with_its_gravity_term(picks, name, gravity):
    """study §3.2 with the payload (§3.8): per step, K_arm,k+1 − K_arm,k = Δt [τ_k − (v_B × P_arm)_k]
    with τ the arm side's gravity moment plus the payload's moment about r_B; with the gravity-free
    row (initial-3r) neither: the payload's load, like the arm's weight, is left to the UAV. (Before
    that choice, a kernel fix of issue 7, initial-3r's arm had to store the payload's angular impulse
    and spun up to a singularity 1.9 s after the grasp.)"""
    r = _completed(picks, name)
    assert r.scenario.laws[0].gravity is gravity
    model, dt, g = r.model, r.scenario.dt, r.model.gravity
    zrt = r.scenario.bodies.zrt
    m_set = sum(model.body(b).mass for b in zrt)
    q, qd = r.q(), r.qd()
    grasp = int(round(r.scenario.payload.grasp_time / dt))
    residual, swapped = [], []
    # the gravity moment of the step from k to k + 1 is taken at q_k (Euler) or q_{k+1} (symplectic)
    late = int(r.scenario.scheme == "symplectic")
    for k in range(grasp, len(r.t) - 1, 53):
        p_arm = kin.momentum(model, q[k], qd[k], zrt)
        v_x_p = r["vx"][k] * p_arm[1] - r["vy"][k] * p_arm[0]
        weight = -g * m_set * (kin.system_cog(model, q[k + late], zrt)[0] - r["x"][k + late])
        payload = (r["ee_x"][k] - r["x"][k]) * r["payload_fy"][k] - (r["ee_y"][k] - r["y"][k]) * r["payload_fx"][k]
        change = r["K_arm"][k + 1] - r["K_arm"][k]
        tau = weight + payload if gravity else 0.0
        residual.append(change - dt * (tau - v_x_p))
        swapped.append(change - dt * ((weight if gravity else payload) - v_x_p))
    print(
        f"\n{name}: per-step residual {np.abs(residual).max():.2g}, with the payload term swapped "
        f"{np.abs(swapped).max():.2g} kg·m²/s"
    )
    assert np.abs(residual).max() < 1e-12  # the exact row: round-off
    assert np.abs(swapped).max() > 1e-4  # Δt × the payload's moment (up to ~1 N·m)


# --- momentum bookkeeping (study eqs 2.2.10–2.2.14) ---------------------------------------------------------------


def _momentum_residual(r, payload=True):
    """L_N − L_0 minus the explicit sum Σ Δt [thrust + gravity + payload, and their moments about the
    moving UAV CoG with −v_B × P], all from the logged columns; system CoG from the logged q."""
    model, dt, g = r.model, r.scenario.dt, r.model.gravity
    mass = model.total_mass
    # the gravity moment of the step from k to k + 1 at q_k (Euler) or q_{k+1} (symplectic)
    q = r.q()[1:] if r.scenario.scheme == "symplectic" else r.q()[:-1]
    xg = np.array([kin.system_cog(model, qk)[0] for qk in q]) - q[:, 0]
    c = {
        k: r[k][:-1]
        for k in ("U1", "U2", "roll", "x", "y", "vx", "vy", "ee_x", "ee_y", "Px", "Py", "payload_fx", "payload_fy")
    }
    fx, fy = (c["payload_fx"], c["payload_fy"]) if payload else (0.0 * c["U1"], 0.0 * c["U1"])
    rates = np.stack(
        [
            -c["U1"] * np.sin(c["roll"]) + fx,
            c["U1"] * np.cos(c["roll"]) - mass * g + fy,
            c["U2"]
            - mass * g * xg
            + (c["ee_x"] - c["x"]) * fy
            - (c["ee_y"] - c["y"]) * fx
            - (c["vx"] * c["Py"] - c["vy"] * c["Px"]),
        ],
        axis=1,
    )
    change = np.array([r[k][-1] - r[k][0] for k in ("Px", "Py", "K")])
    return change - dt * rates.sum(0)


@pytest.mark.parametrize("name", ["dynamic-sliding-battery", "arm-on-slider"])
def test_momentum_changes_by_thrust_gravity_and_payload(picks, name):
    r = picks[name]
    assert r.termination == "completed"
    # measured ≤ 2e-15 (sums of 2e4 terms of ~0.07 kg·m/s each)
    assert np.abs(_momentum_residual(r)).max() < 1e-9
    # the bookkeeping can fail: leaving the payload out misses Σ Δt F_y ≈ −32.7 kg·m/s (and 5.5 in K)
    assert np.abs(_momentum_residual(r, payload=False)).max() > 1.0


# --- behaviour behind the study's comparisons R25–R31 (statuses: tests/test_claims.py) ----------------


def test_dynamic_battery_vibrates_at_its_own_mode_after_the_grasp(picks):
    """The dynamic battery is an undamped oscillator at √(g/|r_s|)/2π = 2.9 Hz (docs/equations.md,
    dynamic balancing laws): the grasp excites it, shifted a little by the coupled roll loop (R27)."""
    dynamic = picks["dynamic-sliding-battery"]
    t, roll = dynamic.t, dynamic["roll"]
    wiggle = roll - savgol_filter(roll, 1001, 3)
    before = np.abs(wiggle[(t > 1.0) & (t < dynamic.scenario.payload.grasp_time)]).max()
    after_mask = t > dynamic.summary["lift_off_time"] + 0.6
    after = np.abs(wiggle[after_mask]).max()
    spectrum = np.abs(np.fft.rfft(wiggle[after_mask] * np.hanning(after_mask.sum())))
    freq = np.fft.rfftfreq(after_mask.sum(), dynamic.scenario.dt)[np.argmax(spectrum)]
    r_s = dynamic.scenario.model.body("battery").joint.origin[1]
    print(f"\nvibration amplitude before grasp {before:.2g} rad, after lift-off {after:.2g} rad, at {freq:.2f} Hz")
    assert after > 30 * before
    assert freq == pytest.approx(math.sqrt(9.81 / abs(r_s)) / (2 * math.pi), rel=0.2)


@pytest.mark.parametrize("config", ["arm-on-slider", "arm-on-slider-3r"])
def test_zero_torque_arms_on_the_slider_pick_at_round_off(picks, config):
    """The zero-torque row gives the arm side the payload's moment too, so the UAV's own angular
    momentum I₀ω changes only by U₂ and the roll stays at round-off (R29, R31)."""
    r = picks[config]
    assert r.termination == "completed"
    assert _max_roll(r) < ROUND_OFF


# --- CLI -----------------------------------------------------------------------------------------------


def test_cli_pick_writes_table_and_figures(tmp_path, capsys):
    out = tmp_path / "pick"
    assert cli.main(["pick", "arm-on-slider", "pick/initial-2r", "--out", str(out), "--no-run-figures"]) == 0
    for f in (
        "pick.csv",
        "pick.md",
        "pick_forces.png",
        "pick_roll.png",
        "pick_trajectory.png",
        "arm-on-slider/summary.json",
        "initial-2r/timeseries.csv",
    ):
        assert (out / f).exists(), f
    table = (out / "pick.md").read_text()
    assert "| arm-on-slider | completed | 14.95 |" in table
    assert cli.main(["pick", "bogus", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "config" in err[0] and "bogus" in err[0]
