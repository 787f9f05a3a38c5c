"""The shared conformance suite of the balancing laws (issues 3 and 4; scikit-learn's
``check_estimator`` idea).

Every law in :data:`aerobalance.balancing.REGISTRY` is checked against the numbered contract of
:mod:`aerobalance.balancing.base`, so a law added later joins without touching this file. Each law
runs in an example scenario: the first preset whose laws include its kind; a registered law that
no preset uses fails here, so its author adds one. Exactness at rest (DESIGN §9 D3) is checked for
every preset in ``test_core.py``, which therefore covers every law as well.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import tomllib
from functools import lru_cache

import numpy as np
import pytest
import tomli_w

import aerobalance as ab
from aerobalance.balancing import REGISTRY, law_from_dict
from aerobalance.balancing import base as law_base
from aerobalance.model import ModelError
from aerobalance.scenario import SetTable
from aerobalance.simulate import solve_start

KINDS = sorted(REGISTRY)
SHORT = 1.0  # s of the 10 s figure-eight: every path of a law runs, in ~1000 steps
ROW_CODES = {getattr(law_base, n) for n in dir(law_base) if n.startswith("ROW_")} - {law_base.ROW_EE}
START_TOL = 1e-9  # what solve_start demands of every residual


@lru_cache(maxsize=None)
def example(kind: str):
    """(scenario, law): the first preset using the law, cut to ``SHORT`` seconds."""
    for name in ab.preset_names():
        s = ab.preset(name, duration=10.0)
        for law in s.laws:
            if law.kind == kind:
                return s.replace(duration=SHORT), law
    pytest.fail(f"balancing law '{kind}' is registered but no preset uses it: add a preset "
                "(a file in src/aerobalance/presets/) so the conformance suite can run it")


def _sets(s):
    return SetTable(s.model, s.bodies)


@lru_cache(maxsize=None)
def _run(kind: str):
    return ab.simulate(example(kind)[0])


def test_every_registered_law_is_checked():
    assert KINDS, "the registry is empty"
    for kind, cls in REGISTRY.items():
        assert cls.kind == kind
        assert isinstance(cls.n_rows, int) and cls.n_rows >= 1


@pytest.mark.parametrize("kind", KINDS)
def test_short_run_has_finite_outputs(kind):
    r = _run(kind)
    assert r.termination == "completed", r.line()
    assert r.t[-1] == pytest.approx(SHORT)
    for name, col in r.columns.items():
        assert np.isfinite(col).all(), name


@pytest.mark.parametrize("kind", KINDS)
def test_runs_are_deterministic(kind):
    a = _run(kind)
    b = ab.simulate(example(kind)[0])
    assert list(a.columns) == list(b.columns)
    for name in a.columns:
        assert np.array_equal(a[name], b[name]), name


@pytest.mark.parametrize("kind", KINDS)
def test_law_and_model_are_frozen_and_never_mutated(kind):
    s, law = example(kind)
    model_before, law_before = copy.deepcopy(s.model), copy.deepcopy(law)
    hashes = hash(s.model), hash(law)
    sets = _sets(s)
    q0 = solve_start(s)
    law.validate(s.model, sets)
    law.compile(s.model, sets)
    law.start_residuals(s.model, q0, sets)
    law.cancelled_static_moment(s.model, q0, sets)
    ab.simulate(s)
    assert s.model == model_before and law == law_before
    assert (hash(s.model), hash(law)) == hashes
    name = dataclasses.fields(law)[0].name if dataclasses.fields(law) else "kind"
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(law, name, getattr(law, name))
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.model.gravity = 0.0


@pytest.mark.parametrize("kind", KINDS)
def test_parameters_round_trip_through_toml(kind):
    _, law = example(kind)
    d = law.to_dict()
    assert d["type"] == kind
    back = law_from_dict(tomllib.loads(tomli_w.dumps(d)))
    assert back == law and type(back) is type(law)
    # and through a whole scenario file
    s = example(kind)[0]
    assert ab.loads(s.to_toml()).laws == s.laws


@pytest.mark.parametrize("kind", KINDS)
def test_compile_gives_kernel_data_within_n_params(kind):
    s, law = example(kind)
    sets = _sets(s)
    ints, floats = law.compile(s.model, sets)
    assert len(ints) <= law_base.N_PARAMS and len(floats) <= law_base.N_PARAMS
    assert all(isinstance(i, (int, np.integer)) and not isinstance(i, bool) for i in ints), ints
    assert all(isinstance(f, (int, float, np.floating)) and not isinstance(f, bool) and math.isfinite(f)
               for f in floats), floats
    assert ints[0] in ROW_CODES, f"first int must be a kernel row code, got {ints[0]}"
    assert law.compile(s.model, _sets(s)) == (ints, floats)  # equal inputs, equal outputs


@pytest.mark.parametrize("kind", KINDS)
def test_start_residuals_vanish_at_the_solved_start_only(kind):
    s, law = example(kind)
    sets = _sets(s)
    q0 = solve_start(s)
    res = law.start_residuals(s.model, q0, sets)
    assert all(isinstance(x, (int, float, np.floating)) for x in res), res
    assert max(map(abs, res), default=0.0) <= START_TOL
    if res:  # the equations constrain the start: moving every joint breaks them
        moved = q0.copy()
        moved[3:] += 0.1
        off = law.start_residuals(s.model, moved, sets)
        assert len(off) == len(res)
        assert max(map(abs, off)) > 1e-4, off
    moment = law.cancelled_static_moment(s.model, q0, sets)
    assert isinstance(moment, (int, float, np.floating)) and math.isfinite(moment)


def _string_fields(law):
    """Fields whose value names something (a joint, a body, an option): a made-up name is bad."""
    for f in dataclasses.fields(law):
        v = getattr(law, f.name)
        if isinstance(v, str):
            yield f.name, "no-such-name"
        elif isinstance(v, tuple) and v and all(isinstance(x, str) for x in v):
            yield f.name, ("no-such-name",)


@pytest.mark.parametrize("kind", KINDS)
def test_bad_parameters_raise_one_line_naming_the_field(kind):
    s, law = example(kind)
    for name, bad in _string_fields(law):
        with pytest.raises(ModelError) as exc:
            s.replace(laws=tuple(dataclasses.replace(x, **{name: bad}) if x is law else x for x in s.laws))
        msg = str(exc.value)
        assert "\n" not in msg
        assert f"laws.{kind}.{name}:" in msg, msg
        assert "no-such-name" in msg, msg
    with pytest.raises(ModelError) as exc:
        law_from_dict({**law.to_dict(), "no_such_parameter": 1}, "laws[0]")
    assert str(exc.value).startswith("laws[0].no_such_parameter: must be a parameter of law")
