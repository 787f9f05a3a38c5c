"""A user's own law, written outside the package (docs/extending.md), runs without editing it."""

import dataclasses
import sys

import numpy as np
import pytest
from plugins import MODULE

import aerobalance as ab
from aerobalance.balancing import BalancingLaw, register_law, registry
from aerobalance.model import ModelError
from aerobalance.simulate import compile_scenario


def plugin():
    return sys.modules[MODULE]


def test_the_docs_plugin_is_registered_and_reads_from_toml():
    cls = plugin().LaggedSlider
    assert registry()["lagged-slider"] is cls
    s = cls.example()
    back = ab.loads(s.to_toml())
    assert back.laws == s.laws and type(back.laws[0]) is cls


def test_with_its_lag_at_one_step_it_is_the_static_sliding_battery_bit_for_bit():
    # q̇ = (q* − q)/τ with τ = Δt is the static law's row (study §2.2), computed the same way,
    # through a function pointer instead of the inlined built-in hook
    base = ab.preset("sliding-battery", duration=10)
    lagged = base.replace(laws=(plugin().LaggedSlider(time_constant=base.dt),))
    a, b = ab.simulate(base), ab.simulate(lagged)
    assert a.termination == b.termination == "completed"
    for name in a.columns:
        assert np.array_equal(a[name], b[name], equal_nan=True), name


def test_a_slower_actuator_balances_less_but_still_balances():
    base = ab.preset("sliding-battery", duration=10)
    ideal = ab.simulate(base).summary["max_abs_roll"]
    lagged = ab.simulate(base.replace(laws=(plugin().LaggedSlider(time_constant=0.2),))).summary["max_abs_roll"]
    none = ab.simulate(ab.preset("initial-2r", duration=10)).summary["max_abs_roll"]
    assert ideal < lagged < none


def test_an_unregistered_law_is_refused_before_anything_runs():
    @dataclasses.dataclass(frozen=True)
    class Unregistered(plugin().LaggedSlider):
        kind = "unregistered-slider"

    s = ab.preset("sliding-battery", duration=10)
    with pytest.raises(ModelError, match=r"^laws\.type: must be a registered law"):
        compile_scenario(s.replace(laws=(Unregistered(),)))


def test_hooks_must_be_compiled_with_the_plugin_signature():
    def plain_python_rows(k, cm, d, t, r):
        pass

    @dataclasses.dataclass(frozen=True)
    class Uncompiled(BalancingLaw):
        kind = "uncompiled"
        Params = plugin().Params
        rows = plain_python_rows

    with pytest.raises(TypeError, match="law_hook"):
        register_law(Uncompiled)
    assert "uncompiled" not in registry()
