"""The study's comparisons R16–R24 (thesis §4.1–4.3) and R32 (thesis ref. [26]) for the redundant arms.

Each test states who beats whom and prints the measured ratio (``pytest -s``; the table is printed
again when the module finishes). Where ours reproduces the study's direction the test asserts it;
where it does not, the study's claim is an ``xfail(strict=True)`` test (it fails loudly if a change
makes it come true) next to a test of what we measure, and docs/redundant.md says why.

The exact 10 s ``initial-3r`` run ends ``singular`` at 8.77 s (DESIGN §9 D9, docs/redundant.md), so
its 10 s comparisons use the window up to 0.2 s before that stop, on both runs. Figures in comments
were measured with these presets (Δt = 1 ms, DESIGN §4 defaults).
"""

from __future__ import annotations

import numpy as np
import pytest
from study_runs import RatioTable, preset_run

import aerobalance as ab
from aerobalance.scenario import Solver

ROUND_OFF_DEG = 1e-10
STUDY_SPEED = 3.0  # rad/s, thesis §4.1–4.2


TABLE = RatioTable(width=52)
record = TABLE.record
ratio_table = TABLE.fixture()


def run(name, duration, label="", **changes) -> ab.Result:
    """The preset run, completed or not (the exact 10 s 3R run stops singular)."""
    return preset_run(name, duration, label, completed=False, **changes)


def window(name, duration):
    """Time limit (s) for comparisons with initial-3r: its whole run, or up to 0.2 s before its stop."""
    r = run("initial-3r", duration)
    return r.t[-1] if r.termination == "completed" else r.t[-1] - 0.2


def peak(name, duration, column, t_max=np.inf):
    r = run(name, duration)
    return float(np.abs(r[column][r.t <= t_max]).max())


def test_exact_initial_3r_survives_19s_and_stops_with_a_named_cause_at_10s():
    assert run("initial-3r", 19.0).termination == "completed"
    r = run("initial-3r", 10.0)
    assert r.termination == "singular" and 8.5 < r.t[-1] < 9.0
    assert r.summary["condition_at_stop"] > r.scenario.stops.condition_limit


# --- §4.1: 3R without compensation vs the 2R arm --------------------------------------------------


@pytest.mark.xfail(strict=True, reason="ours rolls less (0.55x): the gravity-free row cancels the inertial "
                   "moment and the arm CoG offset varies by 20 mm against the 2R arm's 44 mm")
def test_r16_3r_rolls_more_than_2r_at_19s():
    ratio = record("R16", 19, "max roll 3R / 2R", peak("initial-3r", 19.0, "roll") / peak("initial-2r", 19.0, "roll"), "> 1")
    assert ratio > 1.0


def test_r16_3r_roll_versus_2r_as_measured():
    """19 s: 0.55 (study: higher); 10 s (up to 8.57 s): 0.39 (study: slightly better)."""
    r19 = record("R16", 19, "max roll 3R / 2R", peak("initial-3r", 19.0, "roll") / peak("initial-2r", 19.0, "roll"), "higher")
    t = window("initial-3r", 10.0)
    r10 = record("R16", 10, "max roll 3R / 2R (t < 8.57 s)", peak("initial-3r", 10.0, "roll", t) / peak("initial-2r", 10.0, "roll", t), "slightly lower")
    assert 0.4 < r19 < 0.7
    assert r10 < 1.0


@pytest.mark.parametrize("duration", [19.0, 10.0])
def test_r17_3r_translates_less_than_2r(duration):
    """19 s: 0.55; 10 s (t < 8.57 s): 0.54."""
    t = window("initial-3r", duration)
    ratio = record("R17", duration, "max |dx| 3R / 2R", peak("initial-3r", duration, "x", t) / peak("initial-2r", duration, "x", t), "< 1")
    assert ratio < 0.7


def test_r18_3r_joint_2_reaches_about_3_rad_s_at_10s():
    """Up to 0.2 s before the 10 s run's stop, q̇2 peaks at 2.73 rad/s."""
    speed = record("R18", 10, "peak q2 speed, rad/s (t < 8.57 s)", peak("initial-3r", 10.0, "q2_vel", window("initial-3r", 10.0)), "3")
    assert 2.0 < speed < 4.0


def test_r19_dls_lowers_joint_speeds_but_raises_roll():
    """19 s, initial-3r-dls (full row, λ = 2e-3) vs initial-3r (exact): speeds 0.58 vs 1.54 rad/s,
    roll 0.254° vs 0.214°. The 10 s exact run stops, the DLS one completes (0.72°, 1.47 rad/s)."""
    dls, exact = run("initial-3r-dls", 19.0).summary, run("initial-3r", 19.0).summary
    v = record("R19", 19, "peak joint speed DLS / exact", max(dls["max_joint_speed"].values()) / max(exact["max_joint_speed"].values()), "< 1")
    r = record("R19", 19, "max roll DLS / exact", dls["max_abs_roll_deg"] / exact["max_abs_roll_deg"], "> 1")
    assert v < 0.5 and r > 1.1
    assert run("initial-3r-dls", 10.0).termination == "completed"


# --- §4.2: 3R + static sliding battery vs the 2R one -------------------------------------------------


@pytest.mark.parametrize("duration", [19.0, 10.0])
def test_r20_3r_sliding_battery_rolls_an_order_less(duration):
    """Ours: round-off (2.4e-15°) against 6.4e-3° / 3.4e-2°: the zero-torque row and the slider
    together cancel the arm's whole moment, so far more than the study's one order."""
    s3, s2 = run("sliding-battery-3r", duration).summary, run("sliding-battery", duration).summary
    assert s3["termination"] == "completed"
    ratio = record("R20", duration, "max roll 3R / 2R sliding battery", s3["max_abs_roll_deg"] / s2["max_abs_roll_deg"], "~0.1")
    assert ratio < 0.1 and s3["max_abs_roll_deg"] < ROUND_OFF_DEG


@pytest.mark.xfail(strict=True, reason="ours translates 370x less: with zero roll the thrust never tilts, "
                   "so the UAV keeps its x (R3's mechanism), unlike the 2R battery's residual roll")
@pytest.mark.parametrize("duration", [19.0, 10.0])
def test_r21_3r_sliding_battery_translation_is_similar(duration):
    ratio = run("sliding-battery-3r", duration).summary["max_abs_dx"] / run("sliding-battery", duration).summary["max_abs_dx"]
    record("R21", duration, "max |dx| 3R / 2R sliding battery", ratio, "similar")
    assert 0.5 < ratio < 2.0


def test_r21_3r_sliding_battery_joint_2_almost_3_rad_s():
    """q̇2 peaks: 2.54 rad/s (19 s), 4.43 rad/s (10 s)."""
    v19 = record("R21", 19, "peak q2 speed, rad/s", run("sliding-battery-3r", 19.0).summary["max_joint_speed"]["q2"], "almost 3")
    v10 = record("R21", 10, "peak q2 speed, rad/s", run("sliding-battery-3r", 10.0).summary["max_joint_speed"]["q2"], "almost 3")
    assert 2.0 < v19 < STUDY_SPEED < v10 < 5.0


# --- §4.3: 3R on the slider (pseudo-inverse) vs 2R on the slider ----------------------------------------


@pytest.mark.parametrize("duration", [19.0, 10.0])
def test_r22_3r_on_slider_translation_and_roll_are_very_similar(duration):
    """dx 0.74 (both durations); both rolls at round-off (2e-13° vs 3e-15°: DESIGN §9 D14, numerical)."""
    a3, a2 = run("arm-on-slider-3r", duration).summary, run("arm-on-slider", duration).summary
    ratio = record("R22", duration, "max |dx| 3R / 2R on slider", a3["max_abs_dx"] / a2["max_abs_dx"], "very similar")
    assert 0.6 < ratio < 1.0
    assert max(a3["max_abs_roll_deg"], a2["max_abs_roll_deg"]) < ROUND_OFF_DEG


@pytest.mark.parametrize("duration", [19.0, 10.0])
def test_r23_3r_on_slider_arm_joints_slightly_slower(duration):
    """The study's q̇2, q̇3 are our arm joints q1, q2 (its q1 is the slider): 0.92 and 0.61."""
    a3, a2 = (run(n, duration).summary["max_joint_speed"] for n in ("arm-on-slider-3r", "arm-on-slider"))
    r1 = record("R23", duration, "peak q1 speed 3R / 2R on slider", a3["q1"] / a2["q1"], "slightly < 1")
    r2 = record("R23", duration, "peak q2 speed 3R / 2R on slider", a3["q2"] / a2["q2"], "slightly < 1")
    assert r1 < 1.0 and r2 < 1.0


@pytest.mark.xfail(strict=True, reason="ours: the slider is 15 % slower (0.85x); the minimum-norm solution "
                   "spreads the motion over the extra arm joint rather than the slider")
@pytest.mark.parametrize("duration", [19.0, 10.0])
def test_r23_3r_on_slider_slider_slightly_faster(duration):
    a3, a2 = (run(n, duration).summary["max_joint_speed"] for n in ("arm-on-slider-3r", "arm-on-slider"))
    assert record("R23", duration, "peak slider speed 3R / 2R on slider", a3["qc"] / a2["qc"], "slightly > 1") > 1.0


def _excursion(name, duration, joint):
    lo, hi = run(name, duration).summary["joint_range"][joint]
    return hi - lo


@pytest.mark.parametrize("duration", [19.0, 10.0])
def test_r24_3r_on_slider_reduces_the_first_arm_joint_excursion(duration):
    """q1 (the study's q2) range: 0.84 of the 2R's; the slider's: 0.89 (study: almost halved)."""
    r = record("R24", duration, "q1 excursion 3R / 2R on slider",
               _excursion("arm-on-slider-3r", duration, "q1") / _excursion("arm-on-slider", duration, "q1"), "< 1")
    s = record("R24", duration, "slider excursion 3R / 2R on slider",
               _excursion("arm-on-slider-3r", duration, "qc") / _excursion("arm-on-slider", duration, "qc"), "~0.5")
    assert r < 0.9 and s < 1.0


@pytest.mark.xfail(strict=True, reason="ours: 0.89x, not halved: the minimum-norm 3R solution moves the "
                   "slider almost as far as the 2R stack does")
def test_r24_3r_on_slider_halves_the_slider_excursion():
    assert _excursion("arm-on-slider-3r", 19.0, "qc") / _excursion("arm-on-slider", 19.0, "qc") < 0.6


# --- R32: null-space CoG minimisation ------------------------------------------------------------------


def test_r32_null_space_reduces_the_max_uav_displacement():
    """initial-3r-nullspace (k₀ = 300) vs the same EE-only pseudo-inverse with k₀ = 0 (P2's
    comparison): 0.837 (19 s) and 0.833 (10 s), 16.5 % lower on average (P2: 56 %). Against the
    exact initial-3r (zero-torque row, no null space) it is larger: 1.43 at 19 s."""
    ratios = []
    for d in (19.0, 10.0):
        ns = run("initial-3r-nullspace", d).summary["max_abs_dx"]
        off = run("initial-3r-nullspace", d, "k0=0", solver=Solver("weighted-min-norm")).summary["max_abs_dx"]
        ratios.append(record("R32", d, "max |dx| null space / k0 = 0", ns / off, "0.44 (avg)"))
    record("R32", 19, "max |dx| null space / initial-3r", run("initial-3r-nullspace", 19.0).summary["max_abs_dx"]
           / run("initial-3r", 19.0).summary["max_abs_dx"], "< 1")
    assert max(ratios) < 0.9
    assert 0.1 < 1 - np.mean(ratios) < 0.3


@pytest.mark.parametrize("name", ["initial-3r-dls", "initial-3r-nullspace", "sliding-battery-3r", "arm-on-slider-3r"])
@pytest.mark.parametrize("duration", [19.0, 10.0])
def test_redundant_presets_complete_with_peak_speeds_near_the_study(name, duration):
    """Every redundant preset but the exact initial-3r completes both figure-eights with peaks below
    5 rad/s (measured: initial-3r-dls 0.58/1.47, nullspace 0.43/0.85, sliding-battery-3r 2.54/4.43,
    arm-on-slider-3r 0.48/0.92 rad/s at 19/10 s)."""
    s = run(name, duration).summary
    assert s["termination"] == "completed"
    record("speed", duration, f"peak joint speed {name}, rad/s", max(s["max_joint_speed"].values()), "≈ 3")
    assert max(s["max_joint_speed"].values()) < 5.0
