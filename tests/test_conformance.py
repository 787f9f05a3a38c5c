"""The shared conformance suite of the balancing laws (issues 3 and 4; scikit-learn's
``check_estimator`` idea).

Every law in :func:`aerobalance.balancing.registry` — the study's and any registered plug-in (the
docs' own, ``tests/conftest.py``) — is checked against the numbered contract of
:mod:`aerobalance.balancing.base`, so a law added later joins without touching this file. Each law
runs in an example scenario: its own ``example()``, else the first preset whose laws include its
kind; a law with neither fails here, so its author adds one. Exactness at rest is checked here for
every law and in ``test_core.py`` for every preset.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import tomllib
from functools import cache

import numpy as np
import pytest
import tomli_w

import aerobalance as ab
from aerobalance.balancing import law_from_dict, registry
from aerobalance.balancing.base import slots
from aerobalance.kernel import rows_at_start_k
from aerobalance.model import ModelError
from aerobalance.scenario import SetTable
from aerobalance.simulate import compile_scenario, solve_start

KINDS = sorted(registry())
SHORT = 1.0  # s of the 10 s figure-eight: every path of a law runs, in ~1000 steps
START_TOL = 1e-9  # what solve_start demands of every residual
AT_REST = 1e-12  # rad of roll a law may leave at rest over its first steps (round-off)


@cache
def example(kind: str):
    """(scenario, law): the law's own example or the first preset using it, cut to ``SHORT`` seconds."""
    own = registry()[kind].example()
    if own is not None:
        return own.replace(duration=SHORT), next(law for law in own.laws if law.kind == kind)
    for name in ab.preset_names():
        s = ab.preset(name, duration=10.0)
        for law in s.laws:
            if law.kind == kind:
                return s.replace(duration=SHORT), law
    pytest.fail(
        f"balancing law '{kind}' is registered but no preset uses it: add a preset "
        "(a file in src/aerobalance/presets/) so the conformance suite can run it"
    )


def _sets(s):
    return SetTable(s.model, s.bodies)


@cache
def _run(kind: str):
    return ab.simulate(example(kind)[0])


def test_every_registered_law_is_checked():
    assert KINDS, "the registry is empty"
    for kind, cls in registry().items():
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
def test_compile_gives_its_params_record(kind):
    s, law = example(kind)
    params = law.compile(s.model, _sets(s))
    assert type(params) is type(law).Params
    slots(type(params))  # int and float fields only, within the slot counts
    for name in params._fields:
        v = getattr(params, name)
        assert isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool), (name, v)
        assert math.isfinite(v), (name, v)
    assert law.compile(s.model, _sets(s)) == params  # equal inputs, equal outputs


@pytest.mark.parametrize("kind", KINDS)
def test_rows_hook_writes_exactly_its_n_rows(kind):
    # the row count is decided once (n_rows): the hook must fill those rows and touch no other
    s, law = example(kind)
    cs = compile_scenario(s)
    t = next(i for i, x in enumerate(s.laws) if x is law)
    r0 = 2 + sum(type(x).n_rows for x in s.laws[:t])
    A, b = rows_at_start_k(*cs.kernel_args(), cs.plugins, t, r0)
    written = np.isfinite(A).all(axis=1) & np.isfinite(b)
    untouched = np.isnan(A).all(axis=1) & np.isnan(b)
    mine = np.zeros(len(b), bool)
    mine[r0 : r0 + type(law).n_rows] = True
    assert written[mine].all() and untouched[~mine].all(), (written, untouched)


@pytest.mark.parametrize("kind", KINDS)
def test_at_rest_from_the_first_step(kind):
    s, _ = example(kind)
    from aerobalance.trajectories import Hold

    r = ab.simulate(s.replace(trajectory=Hold(time=0.2), duration=None))
    assert r.termination == "completed", r.line()
    assert np.abs(r["roll"]).max() <= AT_REST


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
