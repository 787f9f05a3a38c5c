"""The redundant arms (study §4.1–4.3) beyond the claims R16–R24, which tests/test_claims.py
evaluates from :data:`aerobalance.claims.CLAIMS`: the stop of the exact 10 s ``initial-3r`` run,
R32 (study ref. [26], null-space CoG minimisation) and the redundant presets' completion.

The exact 10 s ``initial-3r`` run ends ``singular`` at 8.77 s (docs/design.md, the 3R feasibility
finding; docs/redundant.md). Figures in comments were measured with these presets (Δt = 1 ms,
the defaults of docs/assumptions.md).
"""

from __future__ import annotations

import numpy as np
import pytest
from study_runs import RatioTable, preset_run

import aerobalance as ab
from aerobalance.scenario import Solver

TABLE = RatioTable(width=52)
record = TABLE.record
ratio_table = TABLE.fixture()


def run(name, duration, label="", **changes) -> ab.Result:
    """The preset run, completed or not (the exact 10 s 3R run stops singular)."""
    return preset_run(name, duration, label, completed=False, **changes)


def test_exact_initial_3r_survives_19s_and_stops_with_a_named_cause_at_10s():
    assert run("initial-3r", 19.0).termination == "completed"
    r = run("initial-3r", 10.0)
    assert r.termination == "singular" and 8.5 < r.t[-1] < 9.0
    assert r.summary["condition_at_stop"] > r.scenario.stops.condition_limit


# --- R16–R24 are evaluated from aerobalance.claims.CLAIMS (tests/test_claims.py) ------------------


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
    record(
        "R32",
        19,
        "max |dx| null space / initial-3r",
        run("initial-3r-nullspace", 19.0).summary["max_abs_dx"] / run("initial-3r", 19.0).summary["max_abs_dx"],
        "< 1",
    )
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
