"""Tests of the core simulator (issue 2): conservation, hover, rest, ``initial-2r``, round trips,
bad inputs, early ends and the CLI.

Figures quoted in comments were measured with this file's own runs (Δt = 1 ms, the docs/assumptions.md
defaults); every tolerance says where it comes from. Agreement with Pinocchio/MuJoCo and the
finite-difference checks of the Jacobians and of H live in ``test_crosscheck.py``.
"""

from __future__ import annotations

import dataclasses
import json
import tomllib

import numpy as np
import pytest
import tomli_w

import aerobalance as ab
from aerobalance import cli
from aerobalance import kernel as K
from aerobalance import kinematics as kin
from aerobalance.model import ModelError, model_from_dict, model_to_dict, uam
from aerobalance.results import Result, load_timeseries
from aerobalance.scenario import PID, Controller, scenario_from_dict
from aerobalance.simulate import compile_scenario, run_compiled, solve_start
from aerobalance.trajectories import Hold

ROUND_OFF = 1e-12  # "to round-off": states of order 0.1–1 carry ~1e-16 per step over ~1e4 steps


def _states(result):
    return result.q(), result.qd()


def _finite(result) -> bool:
    return all(np.isfinite(v).all() for v in result.columns.values())


def _run_with(scenario, **compiled_changes) -> Result:
    """Run a scenario whose compiled arrays are changed (a perturbed start, an integrator preload)
    through the public compile/run path, without adding options to the core."""
    q0 = solve_start(scenario)
    cs = dataclasses.replace(compile_scenario(scenario, q0), **compiled_changes)
    data, cause, detail, cond = run_compiled(cs)
    return Result.from_log(scenario, q0, data, K.CAUSES[cause], detail, cond)


# --- momentum conservation and the system CoG (study eqs 2.2.10–2.2.14) ---------------------------------------

ZERO = PID(0.0, 0.0, 0.0)


def _free_flight(dt: float) -> Result:
    """``initial-2r`` in zero gravity, thrust and roll torque off (U1 = U2 = 0), 10 s figure-eight."""
    base = ab.preset("initial-2r", duration=10.0)
    s = base.replace(model=base.model.replace(gravity=0.0), controller=Controller(ZERO, ZERO, False), dt=dt)
    return ab.simulate(s)


@pytest.fixture(scope="module")
def free_flight():
    return {dt: _free_flight(dt) for dt in (1e-3, 5e-4)}


def test_momentum_conserved_without_gravity_thrust_or_torque(free_flight):
    r = free_flight[1e-3]
    model = r.model
    assert r.termination == "completed"
    assert len(r.t) - 1 >= 10_000
    assert np.all(r["U1"] == 0.0) and np.all(r["U2"] == 0.0)
    # the arm really moves: its own momentum H_m q̇_m is what the base must cancel
    q, qd = _states(r)
    rows = range(0, len(q), 25)
    scale = max(np.abs(kin.momentum_matrix(model, q[i])[:, 3:] @ qd[i, 3:]).max() for i in rows)
    assert scale > 0.05  # measured 0.12 kg·m/s
    # the logged momentum (Px, Py, K about the moving UAV CoG), one value per step
    L0 = np.array([r["Px"][0], r["Py"][0], r["K"][0]])
    for name in ("Px", "Py", "K"):
        assert len(r[name]) == len(r.t)
    logged = np.column_stack([r["Px"], r["Py"], r["K"]])
    assert np.abs(logged - L0).max() <= 1e-12 * scale
    # recomputed from the logged states: the base velocity the loop logs carries L exactly
    recomputed = np.array([kin.momentum(model, q[i], qd[i]) for i in range(len(q))])
    drift = np.abs(recomputed - L0).max() / scale
    print(f"\nfree flight: max |L(q, qd) - L0| / |H_m qd_m| = {drift:.2e} over {len(q) - 1} steps")
    assert drift <= 1e-12  # measured 5e-16
    # zero linear momentum and zero K about r_B: zero angular momentum about any point
    assert np.abs(recomputed).max() <= 1e-12 * scale


def _cog_drift(r) -> float:
    q, _ = _states(r)
    cog = np.array([kin.system_cog(r.model, qi) for qi in q])
    return float(np.abs(cog - cog[0]).max())


def test_system_cog_does_not_move_and_drift_is_first_order(free_flight):
    """P = 0 holds exactly, so ṙ_G = J_G q̇ = 0 at every step; but q ← q + Δt q̇ moves along a
    straight line while r_G(q) is curved, so each step moves the CoG by O(Δt²) and the whole run
    by O(Δt). The bound at Δt = 1 ms is 2.5× the measured 8.1 µm (vs a 0.2 m × 0.1 m
    end-effector path); the halving test shows the drift is the scheme's, not a model error."""
    d1, d2 = _cog_drift(free_flight[1e-3]), _cog_drift(free_flight[5e-4])
    print(f"\nsystem CoG drift: {d1:.3e} m at dt = 1 ms, {d2:.3e} m at 0.5 ms, ratio {d1 / d2:.3f}")
    assert d1 <= 2e-5
    assert 1.9 <= d1 / d2 <= 2.1


# --- hover and rest (docs/design.md: equilibrium start) ---------------------------------------------------------------


def test_hover_balanced_arm_still_holds_altitude_and_roll():
    s = ab.preset("sliding-battery", trajectory=Hold(5.0))
    r = ab.simulate(s)
    assert r.termination == "completed" and r.t[-1] == pytest.approx(5.0)
    for name in ("roll", "x", "y", "omega", "vx", "vy"):
        assert np.abs(r[name]).max() <= ROUND_OFF, name
    for j in s.model.joint_names:
        assert np.abs(r[f"{j}_vel"]).max() <= ROUND_OFF, j
    # thrust = the hover feed-forward M g, roll torque nil (the battery cancels the arm's moment)
    assert np.abs(r["U1"] - s.model.total_mass * s.model.gravity).max() <= ROUND_OFF
    assert np.abs(r["U2"]).max() <= ROUND_OFF


def test_hover_recovers_from_a_roll_perturbation():
    """A 0.05 rad initial roll (the kernel's start pose, ``qb0``) on the balanced UAM: the roll PID
    (study Table 1.2) brings it back. Closed loop I φ⃛ + k_D φ̈ + k_P φ̇ + k_I φ = 0 with I ≈ 0.5 kg·m²
    has a slow real pole near −k_I/k_P ≈ −0.9 /s. Measured: |roll| 2.9e-5 rad after 5 s,
    2.6e-7 after 9.9 s; altitude dip 0.29 mm, 9.6 µm at the end."""
    r = _run_with(ab.preset("sliding-battery", trajectory=Hold(10.0)), qb0=np.array([0.0, 0.0, 0.05]))
    assert r.termination == "completed"
    t, roll = r.t, np.abs(r["roll"])
    assert roll[0] == 0.05
    assert roll[t >= 5.0].max() <= 1e-4
    assert roll[t >= 9.0].max() <= 2e-6
    assert np.abs(r["y"]).max() <= 1e-3
    assert abs(r["y"][-1]) <= 5e-5


@pytest.mark.parametrize("name", ab.preset_names())
def test_every_preset_is_at_rest_from_its_first_step(name):
    """docs/design.md: equilibrium start: with the end-effector held, roll ≡ 0 and the UAV still to round-off; a wrong
    lagged start value shows up as 1e-5 to 2e-3 rad. Worst measured: 6.4e-14 m (arm-on-slider-3r)."""
    r = ab.simulate(ab.preset(name, trajectory=Hold(3.0)))
    assert r.termination == "completed"
    assert np.abs(r["roll"]).max() <= ROUND_OFF
    assert np.abs(r["x"] - r.q0[0]).max() <= ROUND_OFF
    assert np.abs(r["y"] - r.q0[1]).max() <= ROUND_OFF


# --- initial-2r (study §2.1) ----------------------------------------------------------------------


def test_initial_2r_starts_in_equilibrium():
    s = ab.preset("initial-2r")
    q0 = solve_start(s)
    model = s.model
    ee = model.point("ee")
    assert np.all(q0[:3] == 0.0)
    np.testing.assert_allclose(
        kin.point_position(model, q0, ee.body, ee.position) - q0[:2], (0.15, -0.30), rtol=0, atol=1e-12
    )
    assert q0[3 + model.joint_index("q2")] > 0  # the elbow branch of docs/assumptions.md
    # the roll integrator carries the arm's gravity moment about the UAV CoG (docs/design.md: equilibrium start)
    gravity_moment = -(kin.system_cog(model, q0)[0] - q0[0]) * model.total_mass * model.gravity
    assert abs(gravity_moment) > 1e-3  # the 2R arm's CoG is not exactly under the UAV
    r = ab.simulate(s.replace(duration=0.01))
    assert r["U2"][0] + gravity_moment == pytest.approx(0.0, abs=1e-12)
    assert r["U1"][0] == pytest.approx(model.total_mass * model.gravity, rel=1e-15)
    # without the preload the UAV starts out of balance and rolls: the preload is what holds it
    held = s.replace(trajectory=Hold(3.0))
    par = compile_scenario(held, q0).par.copy()
    par[K.P_IPHI0] = 0.0
    unloaded = _run_with(held, par=par)
    print(
        f"\ninitial-2r: static arm moment {gravity_moment:.4f} N m; at rest with the roll integrator not "
        f"preloaded the peak roll is {np.abs(unloaded['roll']).max():.2e} rad"
    )
    assert np.abs(unloaded["roll"]).max() > 1e-3  # measured 2.3e-3 rad


# period (s) -> end-effector max error bound (m), ~2× the measured value
EE_BOUND = {19.0: 1e-4, 10.0: 3e-4}  # measured 4.85e-5 m and 1.50e-4 m


@pytest.fixture(scope="module")
def figure_eights():
    return {T: ab.simulate(ab.preset("initial-2r", duration=T)) for T in EE_BOUND}


@pytest.mark.parametrize("period", list(EE_BOUND))
def test_initial_2r_follows_the_figure_eight(figure_eights, period):
    """The exact solver of J* q̇ = v_des − p₀ with no position feedback (the study's K_p = 0) tracks
    to the O(Δt) error of the explicit scheme: the error is first order in Δt and grows with the
    speed, so the 10 s run's is about three times the 19 s run's."""
    r = figure_eights[period]
    s = r.summary
    assert s["termination"] == "completed" and s["simulated_time"] == pytest.approx(period)
    des = np.column_stack([r["ee_x_des"], r["ee_y_des"]])
    assert np.ptp(des[:, 0]) == pytest.approx(0.2, rel=1e-3) and np.ptp(des[:, 1]) == pytest.approx(0.1, rel=1e-3)
    print(
        f"\ninitial-2r {period:g} s: ee max error {s['ee_max_error']:.3e} m (rms {s['ee_rms_error']:.3e}), "
        f"peak roll {s['max_abs_roll']:.4e} rad ({s['max_abs_roll_deg']:.3f} deg), "
        f"UAV drift |dx| {s['max_abs_dx']:.4f} m, |dy| {s['max_abs_dy']:.2e} m"
    )
    assert s["ee_max_error"] <= EE_BOUND[period]
    assert s["max_abs_roll"] > 1e-3  # measured 6.7e-3 rad (19 s), 2.1e-2 rad (10 s)


def test_faster_figure_eight_rolls_more(figure_eights):
    assert figure_eights[10.0].summary["max_abs_roll"] > 2 * figure_eights[19.0].summary["max_abs_roll"]


# --- TOML round trips ----------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ab.preset_names())
def test_scenario_toml_round_trip_runs_bit_identical(name):
    s = ab.preset(name, duration=10.0).replace(duration=0.3)
    back = ab.loads(s.to_toml())
    assert back == s
    assert back.to_dict() == s.to_dict() and back.hash() == s.hash()
    a, b = ab.simulate(s), ab.simulate(back)
    assert a.termination == b.termination
    assert list(a.columns) == list(b.columns)
    for k in a.columns:
        assert np.array_equal(a[k], b[k]), k


@pytest.mark.parametrize("name", ab.preset_names())
def test_model_toml_round_trip(name):
    m = ab.preset(name).model
    assert model_from_dict(tomllib.loads(tomli_w.dumps(model_to_dict(m)))) == m


# --- bad inputs: one line naming the field and the value ------------------------------------------------


def _set(d, path, value):
    *head, last = path
    for key in head:
        d = d[key]
    d[last] = value


# (change at path, value, the field the message must start with, the value it must show as given,
# repr'd); for an unknown key the value shown is the key itself
MODEL_CASES = [
    (("bodies", "link1", "mass"), -1.0, "model.bodies.link1.mass", "-1.0"),
    (("colour",), "red", "model.colour", "'colour'"),
    (("bodies", "link1", "colour"), "red", "model.bodies.link1.colour", "'colour'"),
    (("bodies", "link1", "joint", "type"), "ball", "model.bodies.link1.joint.type", "'ball'"),
    (("bodies", "link2", "parent"), "nowhere", "model.bodies.link2.parent", "'nowhere'"),
    (("points", "ee", "body"), "link9", "model.points.ee.body", "'link9'"),
    (("base", "mass"), 0.0, "model.base.mass", "0.0"),
]
SCENARIO_CASES = [
    (("colour",), "red", "scenario.colour", "'colour'"),
    (("controller", "gain"), 1.0, "controller.gain", "'gain'"),
    (("laws",), [{"type": "magic"}], "laws[0].type", "'magic'"),
    (("laws",), [{"type": "static-slider", "jiont": "qc"}], "laws[0].jiont", "'jiont'"),
    (("trajectory", "amplitude"), 0.1, "trajectory.amplitude", "'amplitude'"),
    (("trajectory", "period"), -1.0, "trajectory.period", "-1.0"),
    (("dt",), 0.0, "dt", "0.0"),
    (("dt",), 0.5, "dt", "0.5"),
]


def _expect_error(build, d, path, value, field, shown):
    _set(d, path, value)
    with pytest.raises(ModelError) as exc:
        build(d)
    msg = str(exc.value)
    assert "\n" not in msg
    assert msg.startswith(field + ": must be "), msg
    assert msg.endswith(f", got {shown}"), msg


@pytest.mark.parametrize("path, value, field, shown", MODEL_CASES, ids=[c[2] for c in MODEL_CASES])
def test_bad_model_input_names_the_field(path, value, field, shown):
    _expect_error(model_from_dict, model_to_dict(uam("2r", "fixed-battery")), path, value, field, shown)


@pytest.mark.parametrize("path, value, field, shown", SCENARIO_CASES, ids=[f"{c[2]}={c[1]}" for c in SCENARIO_CASES])
def test_bad_scenario_input_names_the_field(path, value, field, shown):
    _expect_error(scenario_from_dict, ab.preset("initial-2r").to_dict(), path, value, field, shown)


# --- early ends keep their data and name their cause -------------------------------------------------------


def test_crash_ends_the_run_with_its_data():
    """No hover feed-forward (the study's written U1): the UAM falls from t = 0 and passes the
    0.5 m crash bound at 0.37 s (measured)."""
    s = ab.preset("initial-2r", duration=10.0, controller=Controller(feedforward=False))
    r = ab.simulate(s)
    assert r.termination == "crash"
    assert 0.1 < r.t[-1] < 1.0 and len(r.t) == round(r.t[-1] / s.dt) + 1
    assert r["y"][-1] < -s.stops.crash_drop <= r["y"][-2]  # the row that crossed the bound is kept
    assert _finite(r)
    assert r.summary["termination"] == "crash" and r.summary["simulated_time"] == r.t[-1]


def test_singular_ends_the_run_with_its_condition_number():
    """docs/design.md: 3R feasibility: ``initial-3r`` with the full zero-torque row from its square start (the preset
    before issue 5) on the 10 s figure-eight drifts into a singular arm (measured: stop at 1.726 s,
    condition estimate 3.2e6 > the limit). Rows up to the last solvable step are kept; the step
    whose matrix was singular is not logged."""
    from aerobalance.balancing import ZeroReactionTorque

    guess = ab.preset("initial-3r-dls").start.guess  # the square 3R start
    s = ab.preset("initial-3r", duration=10.0, laws=(ZeroReactionTorque(),), start=ab.scenario.Start(guess=guess))
    r = ab.simulate(s)
    assert r.termination == "singular"
    assert r.t[-1] < 5.0
    cond = r.summary["condition_at_stop"]
    assert cond is not None and cond > s.stops.condition_limit
    assert r["cond"].max() <= s.stops.condition_limit
    assert _finite(r)


# --- CLI, in process ------------------------------------------------------------------------------------------


SUMMARY_FIELDS = (
    "max_abs_roll",
    "max_abs_dx",
    "max_abs_dy",
    "ee_rms_error",
    "ee_max_error",
    "max_joint_speed",
    "termination",
    "version",
    "scenario_hash",
)
LEADING_COLUMNS = [
    "t",
    "x",
    "y",
    "roll",
    "q1",
    "q2",
    "q1_vel",
    "q2_vel",
    "ee_x",
    "ee_y",
    "ee_x_des",
    "ee_y_des",
    "U1",
    "U2",
]


def test_cli_run_writes_every_output_and_reruns_identically(tmp_path, capsys):
    out = tmp_path / "first"
    argv = ["run", "initial-2r", "--duration", "10", "--out", str(out), "--no-plots", "--format", "csv,npz,mat"]
    assert cli.main(argv) == 0
    stdout = capsys.readouterr().out
    assert stdout.startswith("initial-2r: completed")
    for f in ("timeseries.csv", "timeseries.npz", "timeseries.mat", "summary.json", "scenario.toml", "model.json"):
        assert (out / f).is_file(), f
    summary = json.loads((out / "summary.json").read_text())
    for f in SUMMARY_FIELDS:
        assert f in summary, f
    assert summary["version"] == ab.__version__ and summary["termination"] == "completed"
    assert set(summary["max_joint_speed"]) == {"q1", "q2"}
    assert summary["scenario_hash"] == ab.load(out / "scenario.toml").hash()
    model = json.loads((out / "model.json").read_text())
    for body in model["bodies"].values():
        assert {"parent", "mass", "inertia", "com", "joint"} <= set(body)
        assert {"type", "origin", "angle"} <= set(body["joint"])
    assert "conventions" in model and model["conventions"]["joint_order"] == ["q1", "q2"]
    csv_cols = load_timeseries(out / "timeseries.csv")
    npz_cols = load_timeseries(out / "timeseries.npz")
    assert list(csv_cols)[: len(LEADING_COLUMNS)] == LEADING_COLUMNS
    assert list(csv_cols) == list(npz_cols)
    for k in npz_cols:
        assert np.array_equal(csv_cols[k], npz_cols[k]), k  # the CSV keeps every digit
    from scipy.io import loadmat

    mat = loadmat(out / "timeseries.mat")
    assert np.array_equal(mat["roll"].ravel(), npz_cols["roll"])
    # the written scenario runs again to the same time series, bit for bit
    again = tmp_path / "again"
    assert cli.main(["run", str(out / "scenario.toml"), "--out", str(again), "--no-plots", "--format", "npz"]) == 0
    rerun = load_timeseries(again / "timeseries.npz")
    assert list(rerun) == list(npz_cols)
    for k in npz_cols:
        assert np.array_equal(rerun[k], npz_cols[k]), k


def test_cli_list_names_every_preset(capsys):
    assert cli.main(["list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == ab.preset_names()


def test_cli_bad_preset_is_one_line_exit_2(capsys, tmp_path):
    assert cli.main(["run", "no-such-preset", "--out", str(tmp_path), "--no-plots"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no-such-preset" in err
    assert not any(tmp_path.iterdir())
