"""Design optimisation (docs/optimize.md): the known optimum of a monotonic case, constraints never
broken by a returned design, resuming a study, and one-line errors for a bad spec."""

import math
from pathlib import Path

import pytest

from aerobalance import cli
from aerobalance.optimize import ADDED_MASS, optimize, spec_from_dict

REPO = Path(__file__).resolve().parents[1]
RS = "model.bodies.battery.joint.origin[1]"
LOW, HIGH = -0.06, 0.06  # the study's r_s range (§2.2), over which R4 says the roll falls as r_s falls


def _spec(**changes):
    d = {
        "name": "rs",
        "base": "sliding-battery",
        "duration": 19,
        "trials": 16,
        "batch": 4,
        "seed": 0,
        "variables": [{"path": RS, "low": LOW, "high": HIGH}],
        "objectives": [{"metric": "max_abs_roll_deg"}],
    }
    d.update(changes)
    return spec_from_dict(d)


def test_the_optimiser_finds_the_bound_of_a_monotonic_case(tmp_path):
    from aerobalance.studies import rs_study

    grid = rs_study(duration=19.0)
    rolls = [r["max_roll_deg"] for r in sorted(grid, key=lambda r: r["r_s_m"])]
    assert rolls == sorted(rolls), "the case is not monotonic in r_s: the test's premise fails"
    outcome = optimize(_spec(), tmp_path, workers=1, progress=False)
    assert outcome.chosen is not None
    assert outcome.chosen.values[RS] - LOW <= 0.1 * (HIGH - LOW)
    at_bound = min(rolls)  # the grid's lowest r_s is the bound
    assert outcome.chosen.objectives[0] <= at_bound * 1.05


def test_a_returned_design_never_breaks_a_constraint(tmp_path):
    floor = 0.0064  # deg: a lower bound on the roll makes the low r_s (the unconstrained optimum) infeasible
    spec = _spec(constraints=[{"metric": "max_abs_roll_deg", "min": floor}])
    outcome = optimize(spec, tmp_path, workers=1, progress=False)
    assert any(not t.feasible for t in outcome.trials), "the constraint never bit: the test shows nothing"
    returned = [outcome.chosen, *outcome.pareto]
    assert outcome.chosen is not None
    for t in returned:
        assert t.feasible and t.metrics["max_abs_roll_deg"] >= floor
    assert outcome.chosen.metrics["max_abs_roll_deg"] == min(
        t.metrics["max_abs_roll_deg"] for t in outcome.trials if t.feasible
    )


def test_a_rerun_continues_the_study_and_a_seed_repeats_it(tmp_path):
    first = optimize(_spec(trials=8), tmp_path / "a", workers=1, progress=False)
    more = optimize(_spec(trials=12), tmp_path / "a", workers=1, progress=False)
    assert len(first.trials) == 8 and len(more.trials) == 12
    assert [t.values for t in more.trials[:8]] == [t.values for t in first.trials]
    again = optimize(_spec(trials=8), tmp_path / "b", workers=2, progress=False)
    assert [(t.values, t.objectives) for t in again.trials] == [(t.values, t.objectives) for t in first.trials]


def test_added_mass_is_the_design_mass_less_the_base_mass(tmp_path):
    spec = _spec(
        trials=4,
        variables=[{"path": "model.bodies.battery.mass", "low": 1.0, "high": 3.0}],
        objectives=[{"metric": ADDED_MASS}],
    )
    outcome = optimize(spec, tmp_path, workers=1, progress=False)
    for t in outcome.trials:
        assert math.isclose(t.objectives[0], t.values["model.bodies.battery.mass"] - 2.0, abs_tol=1e-12)


@pytest.mark.parametrize(
    "change, field",
    [
        ({"variables": [{"path": "model.bodies.battery.mass", "low": 3.0, "high": 1.0}]}, "variables[0]"),
        ({"variables": [{"path": "model.bodies.nowhere.mass", "low": 1.0, "high": 3.0}]}, "variables[0].path"),
        ({"objectives": [{"metric": "max_abs_rol"}]}, "objectives[0].metric"),
        ({"objectives": [{"metric": "max_abs_roll_deg", "direction": "down"}]}, "objectives[0].direction"),
        ({"sampler": "cmaes"}, "sampler"),
        ({"trials": 0}, "trials"),
        ({"constraints": [{"metric": "max_abs_dx"}]}, "constraints[0]"),
    ],
)
def test_a_bad_spec_is_refused_in_one_line(change, field, tmp_path, capsys):
    import tomli_w

    d = {
        "base": "sliding-battery",
        "variables": [{"path": RS, "low": LOW, "high": HIGH}],
        "objectives": [{"metric": "max_abs_roll_deg"}],
    }
    d.update(change)
    path = tmp_path / "spec.toml"
    path.write_text(tomli_w.dumps(d))
    assert cli.main(["optimize", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{field}: must be " in err, err


def test_the_smallest_wheel_under_its_speed_limit_is_the_momentum_bound(tmp_path):
    """The wheel stores the arm's angular momentum L (the same for any wheel inertia, the arm's
    motion being prescribed), so its peak speed is L_max / I_w and the smallest inertia under a
    speed limit is I_w = I_0 ω_0 / ω_limit, ω_0 the peak speed of a run with I_0: the optimum sits
    on the constraint."""
    from aerobalance.optimize import load_spec

    spec = load_spec(REPO / "examples" / "optimize" / "reaction_wheel.toml")
    outcome = optimize(spec, tmp_path, workers=1, progress=False)
    limit = spec.constraints[0].max
    i0, w0 = 0.01, outcome.base.metrics["wheel_max_speed"]  # the preset's inertia and its peak speed
    assert outcome.chosen is not None and outcome.chosen.metrics["wheel_max_speed"] <= limit
    assert outcome.chosen.values["model.bodies.wheel.inertia"] == pytest.approx(i0 * w0 / limit, rel=0.05)
