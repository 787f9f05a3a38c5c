"""The study's comparisons R1–R13 (reference digest §6; thesis §2.2–3.3) as direction-of-effect tests.

Each test states who beats whom, prints the measured ratio (``pytest -s`` shows them as they run;
the whole table is printed again when the module finishes) and asserts the study's magnitude
where ours reproduces it. Where ours differs, the test asserts what we measure, the comment
says why, and a sensitivity test pins the cause (an assumed parameter of DESIGN §4 that the
study does not give). docs/claims-chapters-2-3.md is the written account of the same numbers.

Figures in comments were measured with these runs (Δt = 1 ms, DESIGN §4 defaults,
``aerobalance run PRESET --duration 19|10``). Each preset runs once per duration (module cache).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from study_runs import RatioTable, preset_run

import aerobalance as ab
from aerobalance import kinematics as kin
from aerobalance.balancing import CounterweightArm
from aerobalance.scenario import Start
from aerobalance.studies import rs_study

DURATIONS = (19.0, 10.0)
STATIC = ("sliding-battery", "pendulum", "dual-arm-x", "dual-arm-xy")
CHAPTERS_2_3 = ("initial-2r",) + STATIC + ("reaction-wheel", "arm-on-slider", "dynamic-sliding-battery")
R_S = (0.06, 0.03, 0.01, 0.0, -0.01, -0.03, -0.06)  # the study's r_s sweep, m (thesis §2.2)
ROUND_OFF_DEG = 1e-12
GUESS_2R = ab.preset("initial-2r").start.guess  # the 2R presets' elbow-up start

TABLE = RatioTable(width=50)
record = TABLE.record
ratio_table = TABLE.fixture()


def run(name, duration, label="", **changes) -> ab.Result:
    """The completed preset run (``changes``: scenario fields; the label names the variant)."""
    return preset_run(name, duration, label, **changes)


def summary(name, duration, label="", **changes) -> dict:
    return run(name, duration, label, **changes).summary


def roll(name, duration, label="", **changes) -> float:
    return summary(name, duration, label, **changes)["max_abs_roll_deg"]


def dx(name, duration, label="", **changes) -> float:
    return summary(name, duration, label, **changes)["max_abs_dx"]


def displacement_parts(result, stride=10):
    """(max |Δx_G|, max |(m_o/M) Δ(x_o − x_B)|), m: the UAV's x displacement split into the drift of
    the system CoG (pushed by U1 sin φ, so by the roll) and the shift of the other bodies' CoG
    (mass m_o) relative to the UAV, x_B = x_G − (m_o/M)(x_o − x_B); every ``stride``-th step."""
    model = result.model
    others = [b.name for b in model.bodies]
    share = sum(b.mass for b in model.bodies) / model.total_mass
    q = result.q()[::stride]
    x_g = np.array([kin.system_cog(model, qk)[0] for qk in q])
    offset = np.array([kin.system_cog(model, qk, others)[0] - qk[0] for qk in q])
    return np.abs(x_g - x_g[0]).max(), share * np.abs(offset - offset[0]).max()


def with_battery_height(name, r_s):
    """The preset's model with the battery (slider) at body height r_s (m)."""
    model = ab.preset(name).model
    joint = model.body("battery").joint
    return model.with_body("battery", joint=dataclasses.replace(joint, origin=(0.0, r_s)))


# --- Chapter 2: static balancing ------------------------------------------------------------------


@pytest.mark.parametrize("duration, study", [(19.0, 40.0), (10.0, 27.0)])
def test_r1_r2_sliding_battery_rolls_far_less_than_no_balancing(duration, study):
    ratio = roll("initial-2r", duration) / roll("sliding-battery", duration)
    u2 = summary("initial-2r", duration)["max_abs_U2"] / summary("sliding-battery", duration)["max_abs_U2"]
    record("R1/2", duration, "roll initial-2r / sliding-battery", ratio, f">= {study:g}")
    record("R1", duration, "max|U2| initial-2r / sliding-battery", u2, "U2 acts less")
    assert ratio >= study  # ours 60.0 (19 s), 35.7 (10 s)
    assert u2 > 10         # ours 73 and 36: "U2 acts less"


@pytest.mark.parametrize("duration", DURATIONS)
def test_r3_sliding_battery_keeps_the_uav_at_its_initial_x(duration):
    # the UAV would drift 131 mm (19 s) / 167 mm (10 s) without balancing; ours stays within 2.3
    # and 3.4 mm, the residue of the small roll (x is not controlled, DESIGN §3.9): bound 3 %
    frac = dx("sliding-battery", duration) / dx("initial-2r", duration)
    record("R3", duration, "max|dx| sliding-battery / initial-2r", frac, "stays at initial x")
    assert frac < 0.03


@pytest.mark.parametrize("duration", DURATIONS)
def test_r4_roll_falls_monotonically_as_the_battery_moves_down(duration):
    """The r_s study as shipped (the sweep spec rs_study, aerobalance.studies.rs_study)."""
    rows = rs_study(duration=duration)
    assert [r["r_s_m"] for r in rows] == list(R_S)
    assert all(r["termination"] == "completed" for r in rows)
    rolls = [r["max_roll_deg"] for r in rows]
    record("R4", duration, "roll(r_s=+0.06) / roll(r_s=-0.06)", rolls[0] / rolls[-1], "monotonic, lower is better")
    assert np.all(np.diff(rolls) < 0), rolls  # 0.00868 → 0.00570 deg (19 s), 0.0448 → 0.0298 (10 s)


@pytest.mark.parametrize("duration, study", [(19.0, 1.8), (10.0, 1.9)])
def test_r5_pendulum_rolls_less_than_sliding_battery(duration, study):
    ratio = roll("sliding-battery", duration) / roll("pendulum", duration)
    record("R5", duration, "roll sliding-battery / pendulum", ratio, f">= {study:g}")
    # ours 1.78 at 19 s (1 % short of the study's 1.8), 1.99 at 10 s. The ratio is set by the
    # pendulum length (an assumption, 0.25 m; not in the study): see the sensitivity test below
    assert ratio >= (1.7 if duration == 19.0 else study)


@pytest.mark.parametrize("duration", DURATIONS)
def test_r6_pendulum_displaces_the_uav_less_than_sliding_battery(duration):
    ratio = dx("sliding-battery", duration) / dx("pendulum", duration)
    record("R6", duration, "max|dx| sliding-battery / pendulum", ratio, "about 2")
    # NOT the study's "about 2×": ours 6.1 (19 s) and 5.0 (10 s) with the assumed 0.25 m
    # pendulum; 2.4–2.5 with a 0.15 m pendulum (sensitivity test below)
    assert 4.0 < ratio < 7.5
    # why dx and roll ratios differ: both laws hold the CoG offset, so dx is the system CoG's
    # drift, ẍ_G ≈ −g φ, which weighs the roll's mean, not its peak; the slider's mean roll is
    # 14× (19 s) and 11× (10 s) the pendulum's
    for name in ("sliding-battery", "pendulum"):
        drift, shift = displacement_parts(run(name, duration))
        assert shift < 0.05 * drift and drift == pytest.approx(dx(name, duration), rel=0.03)
    mean = np.mean(run("sliding-battery", duration)["roll"]) / np.mean(run("pendulum", duration)["roll"])
    record("R6", duration, "mean roll sliding-battery / pendulum", mean, "-")
    assert mean > 8.0


# the pendulum length at which our R5 and R6 both come close to the study's figures
SHORT_PENDULUM = 0.15


def short_pendulum():
    model = ab.preset("pendulum").model
    return model.with_body("pendulum", com=(SHORT_PENDULUM, 0.0))


@pytest.mark.parametrize("duration, study", [(19.0, 1.8), (10.0, 1.9)])
def test_r5_r6_pendulum_length_sets_the_ratios(duration, study):
    """Sensitivity: with a 0.15 m pendulum R5 holds at both durations and R6 is close to 2.

    Over 0.10–0.25 m the roll ratio rises from 1.42 to a peak of 2.8 (19 s) / 3.2 (10 s) at
    0.21 m and falls to 1.78 / 1.99 at 0.25 m; the dx ratio runs 1.5 → 6.9 → 6.1. The study's
    pendulum is as long as a link (thesis §2.3), and scaling links, pendulum, start and
    figure-eight together (×0.6…×1.2) keeps our ratios (R5 1.74–1.78 at 19 s, R6 4.8–6.1), so
    what matters is a pendulum shorter than the links, which the study's text does not say.
    """
    label = f"pendulum {SHORT_PENDULUM} m"
    r = roll("sliding-battery", duration) / roll("pendulum", duration, label, model=short_pendulum())
    d = dx("sliding-battery", duration) / dx("pendulum", duration, label, model=short_pendulum())
    record("R5", duration, f"roll ratio, pendulum {SHORT_PENDULUM} m", r, f">= {study:g}")
    record("R6", duration, f"dx ratio, pendulum {SHORT_PENDULUM} m", d, "about 2")
    assert r >= study        # 1.86 (19 s), 1.93 (10 s)
    assert 1.5 < d < 3.0     # 2.50, 2.37


@pytest.mark.parametrize("duration", DURATIONS)
def test_r7_dual_arm_x_is_comparable_to_the_pendulum(duration):
    roll_ratio = roll("dual-arm-x", duration) / roll("pendulum", duration)
    dx_ratio = dx("dual-arm-x", duration) / dx("pendulum", duration)
    record("R7", duration, "roll dual-arm-x / pendulum", roll_ratio, "> 1 (worse)")
    record("R7", duration, "max|dx| dual-arm-x / pendulum", dx_ratio, "> 1 (worse)")
    # NOT the study's "worse, especially than the pendulum": with the default balanced start
    # (counterweight CoG 0.19 m below the UAV CoG, elbow q4 < 0) ours is 7–8 % better in roll
    # (0.93, 0.92) and within 7 % in dx (1.07, 0.94); it still beats the sliding battery.
    # The start's free parameter decides the order (next test)
    assert 0.85 < roll_ratio < 1.0
    assert 0.85 < dx_ratio < 1.15
    assert roll("dual-arm-x", duration) < roll("sliding-battery", duration)


def dual_start(variant, height):
    return dict(laws=(CounterweightArm(("cw1", "cw2"), variant, start_height=height),),
                start=Start(guess=GUESS_2R + (("q3", -0.3), ("q4", -1.5))))


@pytest.mark.parametrize("duration", DURATIONS)
def test_r7_counterweight_start_height_decides_the_order(duration):
    """Sensitivity: a more stretched counterweight arm (CoG 0.21 m below instead of 0.19 m)
    rolls more than the pendulum, as in the study; 0.15 m rolls half as much.

    Start height −0.15/−0.17/−0.19/−0.21/−0.23 m: roll / pendulum = 0.49/0.65/0.93/1.21/1.48
    (19 s), 0.57/0.69/0.92/1.16/1.41 (10 s); the other elbow branch at −0.19 m gives 1.16/1.08.
    """
    low = roll("dual-arm-x", duration, "cw at -0.21 m", **dual_start("x", -0.21)) / roll("pendulum", duration)
    high = roll("dual-arm-x", duration, "cw at -0.15 m", **dual_start("x", -0.15)) / roll("pendulum", duration)
    record("R7", duration, "roll dual-arm-x (cw at -0.21 m) / pendulum", low, "> 1 (worse)")
    record("R7", duration, "roll dual-arm-x (cw at -0.15 m) / pendulum", high, "> 1 (worse)")
    assert low > 1.1
    assert high < 0.7


@pytest.mark.parametrize("duration", DURATIONS)
def test_r8_dual_arm_xy_cancels_y_translation_and_u1_barely_acts(duration):
    xy, x = run("dual-arm-xy", duration), run("dual-arm-x", duration)
    dy = xy.summary["max_abs_dy"] / x.summary["max_abs_dy"]
    u1 = np.ptp(xy["U1"]) / np.ptp(x["U1"])
    roll_ratio = xy.summary["max_abs_roll_deg"] / x.summary["max_abs_roll_deg"]
    record("R8", duration, "max|dy| dual-arm-xy / dual-arm-x", dy, "almost cancelled")
    record("R8", duration, "range of U1 dual-arm-xy / dual-arm-x", u1, "U1 barely acts")
    record("R8", duration, "roll dual-arm-xy / dual-arm-x", roll_ratio, "> 1 (higher)")
    assert dy < 0.01          # 0.0011 mm against 1.09 mm (19 s); 0.0057 against 3.17 (10 s)
    assert u1 < 0.01          # 9.2e-5 N against 0.075 N (19 s); 5.9e-4 against 0.28 (10 s)
    assert roll_ratio > 1.3   # 1.76, 1.72


# --- Chapter 3: dynamic balancing -----------------------------------------------------------------


@pytest.mark.parametrize("duration, study", [(19.0, 5.0), (10.0, 6.6)])
def test_r9_reaction_wheel_rolls_far_less_than_pendulum(duration, study):
    ratio = roll("pendulum", duration) / roll("reaction-wheel", duration)
    s = summary("reaction-wheel", duration)
    record("R9", duration, "roll pendulum / reaction-wheel", ratio, f">= {study:g}")
    record("R9", duration, "wheel max speed (rad/s)", s["wheel_max_speed"], "infeasible")
    record("R9", duration, "wheel max acceleration (rad/s^2)", s["wheel_max_acceleration"], "infeasible")
    assert ratio >= study  # 12.0 (19 s), 12.1 (10 s)
    # 270 rad/s (2580 rpm) at 19 s, 141 rad/s at 10 s; 79 and 77 rad/s²: within the assumed
    # 600 rad/s limit, so the study's "infeasible" is not reproduced with I_RW = 0.01 kg m²
    # (an assumption); the next test shows the speed scales as 1/I_RW
    assert s["wheel_speed_excess"] == 0.0


def test_r9_wheel_speed_is_the_arm_s_angular_impulse_over_i_rw():
    """The wheel stores ∫T dt, so its speed and acceleration scale as 1/I_RW: the study's
    verdict depends on its (unstated) wheel. Halving I_RW doubles both to within 2 %."""
    model = ab.preset("reaction-wheel").model
    half = model.with_body("wheel", inertia=model.body("wheel").inertia / 2)
    base, small = summary("reaction-wheel", 19.0), summary("reaction-wheel", 19.0, "I_RW/2", model=half)
    speed = small["wheel_max_speed"] / base["wheel_max_speed"]
    acc = small["wheel_max_acceleration"] / base["wheel_max_acceleration"]
    record("R9", 19.0, "wheel speed, I_RW/2 over I_RW", speed, "-")
    assert speed == pytest.approx(2.0, rel=0.02)
    assert acc == pytest.approx(2.0, rel=0.02)


@pytest.mark.parametrize("duration", DURATIONS)
def test_r10_arm_on_slider_rolls_least_with_feasible_joints(duration):
    best = summary("arm-on-slider", duration)
    others = [n for n in CHAPTERS_2_3 if n != "arm-on-slider"]
    runner_up = min(roll(n, duration) for n in others)
    balanced_dx = [dx(n, duration) for n in STATIC + ("dynamic-sliding-battery",)]
    record("R10", duration, "roll arm-on-slider (deg)", best["max_abs_roll_deg"], "lowest of all")
    record("R10", duration, "max|dx| arm-on-slider / smallest other", best["max_abs_dx"] / min(balanced_dx),
           "comparable")
    assert best["max_abs_roll_deg"] < min(ROUND_OFF_DEG, runner_up)
    # comparable, in fact the smallest: 0.12 mm (19 s) and 0.42 mm (10 s) against 0.18–2.3 and 0.45–3.4
    assert best["max_abs_dx"] <= 1.5 * min(balanced_dx)
    # feasible: within the model's joint ranges and the study's 2 rad/s and 0.3 m/s (§3.4)
    assert best["joints_over_speed_limit"] == [] and best["joints_over_position_limit"] == []


@pytest.mark.parametrize("duration", DURATIONS)
def test_r11_dynamic_battery_rolls_orders_of_magnitude_more_than_arm_on_slider(duration):
    ratio = roll("dynamic-sliding-battery", duration) / roll("arm-on-slider", duration)
    record("R11", duration, "roll dynamic-sliding-battery / arm-on-slider", ratio, "about 100")
    # the study's ~100× becomes ~1e11 here: our arm-on-slider is exact in the discrete scheme
    # (roll at round-off, 2e-15 deg), so the ratio only says "at least two orders"; the
    # physical floor of that preset is the O(Δt) scheme error (DESIGN §9 D14)
    assert ratio > 100


@pytest.mark.parametrize("duration", DURATIONS)
def test_r12_dynamic_battery_displacement_versus_arm_on_slider(duration):
    ratio = dx("dynamic-sliding-battery", duration) / dx("arm-on-slider", duration)
    record("R12", duration, "max|dx| dynamic-sliding-battery / arm-on-slider", ratio, "< 1 (slightly smaller)")
    # NOT the study's "slightly smaller": ours 1.55 (19 s) and 1.07 (10 s) larger. With the
    # battery at r_s = −0.10 m (both presets) the 10 s ratio is 0.72 as in the study; at 19 s
    # no r_s in −0.01…−0.10 m gets below 1.37 (docs/claims-chapters-2-3.md)
    assert 1.0 < ratio < 2.0
    # why: the arm-on-slider's roll is zero, so its system CoG stays put and all its dx is the
    # shift of battery + arm against the UAV (0.115, 0.416 mm). The dynamic battery's shift is
    # slightly smaller, as the study says (0.102, 0.374 mm: ratio 0.89, 0.90), but its residual
    # roll adds a CoG drift (0.19, 0.18 mm) that arm-on-slider does not have
    drift_dyn, shift_dyn = displacement_parts(run("dynamic-sliding-battery", duration))
    drift_aos, shift_aos = displacement_parts(run("arm-on-slider", duration))
    record("R12", duration, "battery+arm shift dynamic / arm-on-slider", shift_dyn / shift_aos, "< 1 (slightly smaller)")
    assert 0.8 < shift_dyn / shift_aos < 1.0
    assert drift_aos < 0.02 * drift_dyn


def test_r12_battery_height_turns_the_10s_order():
    model_dyn = with_battery_height("dynamic-sliding-battery", -0.10)
    model_aos = with_battery_height("arm-on-slider", -0.10)
    ratio = (dx("dynamic-sliding-battery", 10.0, "r_s=-0.10", model=model_dyn)
             / dx("arm-on-slider", 10.0, "r_s=-0.10", model=model_aos))
    record("R12", 10.0, "dx ratio with r_s = -0.10 m", ratio, "< 1 (slightly smaller)")
    assert 0.5 < ratio < 0.9  # 0.72


@pytest.mark.parametrize("duration", DURATIONS)
def test_r13_dynamic_battery_joint_speeds_versus_arm_on_slider(duration):
    dyn = summary("dynamic-sliding-battery", duration)["max_joint_speed"]
    aos = summary("arm-on-slider", duration)["max_joint_speed"]
    ratios = {j: dyn[j] / aos[j] for j in ("q1", "q2", "qc")}
    record("R13", duration, "max|q1_vel| dynamic / arm-on-slider", ratios["q1"], "similar")
    record("R13", duration, "max|q2_vel| dynamic / arm-on-slider", ratios["q2"], "similar")
    record("R13", duration, "max|qc_vel| dynamic / arm-on-slider", ratios["qc"], "> 2")
    # revolute similar, as in the study: q1 0.80, q2 0.93 at both durations
    assert 0.7 < ratios["q1"] < 1.3 and 0.7 < ratios["q2"] < 1.3
    # prismatic NOT "more than double": 1.18 at both durations. Our dynamic battery moves as
    # the static one does (its speed is within 2 % of sliding-battery's) plus a weakly excited
    # 3.2 Hz oscillation; a study battery vibrating more strongly would double the speed
    vib = np.abs(run("dynamic-sliding-battery", duration)["qc_vel"] - run("sliding-battery", duration)["qc_vel"]).max()
    record("R13", duration, "max|qc_vel dynamic - static| (m/s)", vib, "-")
    assert 1.0 < ratios["qc"] < 1.5
    assert dyn["qc"] == pytest.approx(summary("sliding-battery", duration)["max_joint_speed"]["qc"], rel=0.05)
