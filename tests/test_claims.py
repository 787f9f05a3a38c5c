"""The study's comparisons R1–R31 (study §2.2–5.3), evaluated from :data:`aerobalance.claims.CLAIMS`.

Every claim's status on the built-in defaults is compared with ``tests/claim_statuses.toml``:
a status that changes fails here and is edited there deliberately, with its reason. The
thresholds live in ``CLAIMS`` only; the reasons are written from the measured figures, which
``pytest -s`` prints. The other tests here pin the causes of the deviations the reasons name,
by running the claim itself on a changed preset (a sensitivity study) or by a decomposition
that holds by construction; docs/claims.md is the generated account of the same numbers.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from study_runs import preset_run, shared_study_runs, study_runs

import aerobalance as ab
from aerobalance import kinematics as kin
from aerobalance.balancing import CounterweightArm
from aerobalance.claims import (
    BY_ID,
    CLAIMS,
    NOT_REPRODUCED,
    PERIODS,
    REPRODUCED,
    STATUSES,
    Outcome,
    StudyRuns,
    scheme_disagreements,
)
from aerobalance.scenario import Start

GUESS_2R = ab.preset("initial-2r").start.guess  # the 2R presets' elbow-up start
EXPECTED = tomllib.loads((Path(__file__).parent / "claim_statuses.toml").read_text())


@pytest.fixture(scope="module")
def runs() -> StudyRuns:
    return shared_study_runs()


EXPECTED_EULER = EXPECTED.pop("euler")


def test_the_expected_file_lists_every_claim_once_with_a_known_status():
    assert list(EXPECTED) == [c.id for c in CLAIMS] == [f"R{i}" for i in range(1, 32)]
    assert set(EXPECTED.values()) | set(EXPECTED_EULER.values()) <= set(STATUSES)


def test_the_euler_scheme_disagrees_exactly_where_the_expected_file_says(runs):
    disagreements = {claim.id: euler.status for claim, _, euler in scheme_disagreements(runs, "euler")}
    assert disagreements == EXPECTED_EULER


@pytest.mark.parametrize("claim", CLAIMS, ids=[c.id for c in CLAIMS])
def test_claim_status(claim, runs):
    outcome = claim.evaluate(runs)
    print(
        f"\n{claim.id} (study §{claim.section}) {claim.text}\n  ours: {outcome.measured}\n"
        f"  {outcome.status}{': ' + outcome.reason if outcome.reason else ''}"
    )
    assert outcome.status == EXPECTED[claim.id], (
        f"{claim.id} is now '{outcome.status}' (expected '{EXPECTED[claim.id]}'): {outcome.measured}; "
        f"{outcome.reason} — if the change is meant, edit tests/claim_statuses.toml and say why"
    )
    assert (outcome.status == REPRODUCED) == (outcome.reason == "")


def _fake_runs(rolls: dict[str, float]) -> StudyRuns:
    """Runs whose summaries carry only the given max |roll| (deg) at both periods."""
    return StudyRuns(summaries={(n, p): {"max_abs_roll_deg": v} for n, v in rolls.items() for p in PERIODS})


def test_reasons_are_written_from_the_measured_figures():
    """A reason states the figures it was given, not typed ones: R5 on made-up rolls names them."""
    outcome = BY_ID["R5"].evaluate(_fake_runs({"sliding-battery": 3.0, "pendulum": 2.5}))
    assert outcome.status == NOT_REPRODUCED and "1.2× (19 s)" in outcome.reason and "1.8×" in outcome.reason
    outcome = BY_ID["R5"].evaluate(_fake_runs({"sliding-battery": 4.0, "pendulum": 2.0}))
    assert outcome == Outcome("max |roll| sliding-battery / pendulum: 2× (19 s), 2× (10 s)", REPRODUCED)


def test_a_claim_whose_study_was_not_run_says_so():
    outcome = BY_ID["R4"].evaluate(StudyRuns())
    assert outcome.status == "not applicable" and "rs" in outcome.reason


# --- the causes the reasons name -----------------------------------------------------------------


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


def test_r5_r6_a_pendulum_shorter_than_the_links_reproduces_both():
    """R5 and R6 hold with a 0.15 m pendulum (the default 0.25 m is an assumption; the study's
    text does not give it): the pendulum length decides both ratios (docs/claims.md)."""
    model = ab.preset("pendulum").model.with_body("pendulum", com=(0.15, 0.0))
    variant = study_runs({"pendulum": dict(model=model)})
    for claim in ("R5", "R6"):
        outcome = BY_ID[claim].evaluate(variant)
        print(f"\n{claim}, pendulum 0.15 m: {outcome.measured}")
        assert outcome.status == REPRODUCED, outcome


@pytest.mark.parametrize("period", PERIODS)
def test_r6_the_drift_follows_the_mean_roll_not_its_peak(period):
    """Both laws hold the CoG offset, so the UAV's x displacement is the system CoG's drift
    (ẍ_G ≈ −g φ: the roll's integral), and the dx ratio is nearer the mean-roll ratio than the
    peak-roll ratio."""
    slider, pendulum = (preset_run(n, period) for n in ("sliding-battery", "pendulum"))
    for r in (slider, pendulum):
        drift, shift = displacement_parts(r)
        assert shift < 0.05 * drift and drift == pytest.approx(r.summary["max_abs_dx"], rel=0.03)
    dx = slider.summary["max_abs_dx"] / pendulum.summary["max_abs_dx"]
    peak = slider.summary["max_abs_roll_deg"] / pendulum.summary["max_abs_roll_deg"]
    mean = np.mean(slider["roll"]) / np.mean(pendulum["roll"])
    print(f"\nR6 ({period:g} s): dx ratio {dx:.3g}, mean-roll ratio {mean:.3g}, peak-roll ratio {peak:.3g}")
    assert abs(math.log(dx / mean)) < abs(math.log(dx / peak))


def _counterweight_start(height):
    return dict(
        laws=(CounterweightArm(("cw1", "cw2"), "x", start_height=height),),
        start=Start(guess=GUESS_2R + (("q3", -0.3), ("q4", -1.5))),
    )


@pytest.mark.parametrize("height, status", [(-0.21, REPRODUCED), (-0.15, NOT_REPRODUCED)])
def test_r7_the_counterweight_start_height_decides_the_order(height, status):
    """A more stretched counterweight arm (CoG 0.21 m below the UAV's instead of 0.19 m) rolls
    more than the pendulum, as in the study; a shorter one (0.15 m) rolls less."""
    outcome = BY_ID["R7"].evaluate(study_runs({"dual-arm-x": _counterweight_start(height)}))
    print(f"\nR7, counterweight CoG at {height} m: {outcome.measured}")
    assert outcome.status == status


def test_r9_wheel_speed_is_the_arm_s_angular_impulse_over_i_rw():
    """The wheel stores ∫T dt, so its speed and acceleration scale as 1/I_RW: the study's
    verdict "infeasible" depends on its (unstated) wheel. Halving I_RW doubles both to within 2 %."""
    model = ab.preset("reaction-wheel").model
    half = model.with_body("wheel", inertia=model.body("wheel").inertia / 2)
    base = preset_run("reaction-wheel", 19.0).summary
    small = preset_run("reaction-wheel", 19.0, "I_RW/2", model=half).summary
    assert small["wheel_max_speed"] / base["wheel_max_speed"] == pytest.approx(2.0, rel=0.02)
    assert small["wheel_max_acceleration"] / base["wheel_max_acceleration"] == pytest.approx(2.0, rel=0.02)


@pytest.mark.parametrize("period", PERIODS)
def test_r12_the_shift_the_laws_set_is_smaller_the_roll_drift_is_not(period):
    """arm-on-slider's roll is zero, so its system CoG stays put and all its dx is the shift of
    battery + arm against the UAV; the dynamic battery's shift is smaller, as the study says, but
    its residual roll adds a CoG drift that arm-on-slider does not have."""
    drift_dyn, shift_dyn = displacement_parts(preset_run("dynamic-sliding-battery", period))
    drift_aos, shift_aos = displacement_parts(preset_run("arm-on-slider", period))
    print(f"\nR12 ({period:g} s): shift ratio {shift_dyn / shift_aos:.3g}, drifts {drift_dyn:.3g} / {drift_aos:.3g} m")
    assert shift_dyn / shift_aos < BY_ID["R12"].threshold["below"]
    # an order of magnitude apart (symplectic default: 16× at 19 s, 32× at 10 s; the study's Euler,
    # whose larger lag of T rolls the dynamic battery more: > 50×)
    assert drift_aos < 0.1 * drift_dyn


def test_r12_a_lower_battery_turns_the_10s_order():
    changes = {n: dict(model=with_battery_height(n, -0.10)) for n in ("dynamic-sliding-battery", "arm-on-slider")}
    r = [preset_run(n, 10.0, "r_s=-0.10", **c).summary["max_abs_dx"] for n, c in changes.items()]
    print(f"\nR12 (10 s), r_s = -0.10 m: dx ratio {r[0] / r[1]:.3g}")
    assert r[0] / r[1] < BY_ID["R12"].threshold["below"]


@pytest.mark.parametrize("period", PERIODS)
def test_r13_the_dynamic_battery_moves_as_the_static_one_does(period):
    """Its slider speed is the static battery's (within 5 %) plus a weakly excited oscillation,
    so it cannot double arm-on-slider's."""
    dyn = preset_run("dynamic-sliding-battery", period).summary["max_joint_speed"]["qc"]
    static = preset_run("sliding-battery", period).summary["max_joint_speed"]["qc"]
    assert dyn == pytest.approx(static, rel=0.05)
