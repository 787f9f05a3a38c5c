"""The robustness study (docs/robustness.md): the same tables whatever the executor or worker
count, common random numbers across configurations, and the ranking's bootstrap against the
asymptotic distribution of a sample median."""

import math

import numpy as np
import pytest

from aerobalance.robustness import (
    COM_SPREAD,
    LENGTH_SPREAD,
    MASS_SPREAD,
    Condition,
    GroupRuns,
    ranking,
    run_study,
    statistics,
    uncertain_values,
)

CONFIGS = ["initial-2r", "sliding-battery"]
STILL = [Condition("still")]


def _tables(out, **kwargs):
    groups = run_study(CONFIGS, STILL, 4, out, uncertainty=True, duration=2.0, progress=False, **kwargs)
    return statistics(groups), ranking(groups)


def test_the_tables_do_not_depend_on_the_executor_or_the_worker_count(tmp_path):
    one = _tables(tmp_path / "one", workers=1)
    assert one == _tables(tmp_path / "two", workers=2)
    assert one == _tables(tmp_path / "ray", executor="ray", workers=2)
    assert one == _tables(tmp_path / "one", workers=1)  # resumed from the record: nothing rerun, same tables


def test_a_shared_body_gets_the_same_draw_in_every_configuration():
    from aerobalance.presets import preset

    a = uncertain_values(preset("initial-2r").to_dict(), seed=3)
    b = uncertain_values(preset("sliding-battery").to_dict(), seed=3)
    shared = set(a) & set(b)
    assert "model.bodies.link1.mass" in shared and "model.base.mass" in shared
    assert all(a[p] == b[p] for p in shared)
    assert a != uncertain_values(preset("initial-2r").to_dict(), seed=4)
    base = preset("sliding-battery").to_dict()["model"]
    for seed in range(50):
        v = uncertain_values(preset("sliding-battery").to_dict(), seed)
        assert abs(v["model.bodies.battery.mass"] / base["bodies"]["battery"]["mass"] - 1) <= MASS_SPREAD
        assert abs(v["model.bodies.link2.com[0]"] - base["bodies"]["link2"]["com"][0]) <= COM_SPREAD
        assert "model.bodies.link2.com[1]" not in v  # off its axis a pendulum's bob is refused
        assert abs(v["model.bodies.link2.joint.origin[0]"] / base["bodies"]["link2"]["joint"]["origin"][0] - 1) <= (
            LENGTH_SPREAD
        )


def test_the_realistic_profile_draws_the_gyro_bias_per_seed():
    from aerobalance.robustness import GYRO_BIAS_SPREAD, group_spec

    spec = group_spec("sliding-battery", Condition("still", realistic=True), 3, True, 1.0)
    biases = [run.values["sensors.gyro_bias"] for run in spec.runs()]
    assert len(set(biases)) == 3 and all(abs(b) <= GYRO_BIAS_SPREAD for b in biases)


def _group(name, rolls, terminations=None):
    terms = terminations or ["completed"] * len(rolls)
    return GroupRuns(name, "still", {"max_abs_roll_deg": list(rolls), "termination": terms})


def test_the_median_interval_is_the_asymptotic_one_of_a_sample_median():
    """For n draws of N(μ, σ²) the sample median is asymptotically N(μ, πσ²/(2n)) (Laplace; e.g.
    Stuart & Ord, Kendall's Advanced Theory of Statistics, §10.10): a 95 % interval of half-width
    1.96 σ √(π/(2n))."""
    n, sigma = 400, 1.0
    rolls = np.random.default_rng(1).normal(10.0, sigma, n)
    row = ranking([_group("a", rolls)])[0]
    half = (row["median_ci_high"] - row["median_ci_low"]) / 2
    assert half == pytest.approx(1.96 * sigma * math.sqrt(math.pi / (2 * n)), rel=0.2)


def test_the_ranking_orders_by_completed_share_then_median():
    rng = np.random.default_rng(2)
    groups = [
        _group("worse", rng.normal(3.0, 0.1, 50)),
        _group("best", rng.normal(1.0, 0.1, 50)),
        _group("tied-a", rng.normal(2.0, 0.5, 50)),
        _group("tied-b", rng.normal(2.0, 0.5, 50)),
        _group("crashes", [0.1] * 49 + [0.1], ["completed"] * 49 + ["crash"]),
        _group("crashes-more", [0.05] * 40 + [0.1] * 10, ["completed"] * 40 + ["crash"] * 10),
    ]
    rows = {r["configuration"]: r for r in ranking(groups)}
    assert rows["best"]["rank"] == 1 and (rows["best"]["rank_ci_low"], rows["best"]["rank_ci_high"]) == (1, 1)
    assert rows["worse"]["rank"] == 4 and rows["crashes"]["rank"] == 5 and rows["crashes-more"]["rank"] == 6
    for r in rows.values():  # the bootstrap's rank interval holds the rank
        assert r["rank_ci_low"] <= r["rank"] <= r["rank_ci_high"]
    assert rows["crashes"]["completed_share"] == pytest.approx(49 / 50)
    for name in ("tied-a", "tied-b"):  # indistinguishable: each interval covers both places
        assert rows[name]["rank_ci_low"] == 2 and rows[name]["rank_ci_high"] == 3
    stats = {r["configuration"]: r for r in statistics(groups)}
    assert stats["crashes"]["completed_share"] == pytest.approx(49 / 50) and stats["crashes"]["runs"] == 50
