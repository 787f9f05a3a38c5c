"""The trajectory registry and its conformance suite (issue 14 items 5 and 7).

Every registered trajectory passes :func:`aerobalance.trajectories.check_trajectory`
(parametrized over the registry, so a new one joins without being named here); the checks
themselves are shown to fail on trajectories broken on purpose; a trajectory from outside the
package joins through :func:`register_trajectory` or an entry point; the example of
docs/extending.md runs as written.
"""

from __future__ import annotations

import dataclasses
import sys
import types
from importlib.metadata import EntryPoint

import numpy as np
import pytest
from plugins import extending_section

import aerobalance as ab
import aerobalance.entry_points
from aerobalance.model import ModelError
from aerobalance.trajectories import (
    FigureEight,
    Line,
    Picking,
    check_trajectory,
    register_trajectory,
    registry,
    trajectory_from_dict,
    trajectory_types,
)


@pytest.fixture
def clean_registry(monkeypatch):
    """The registry as shipped, restored afterwards (a test's plug-ins do not leak)."""
    monkeypatch.setattr(registry, "_REGISTRY", dict(registry._REGISTRY))
    monkeypatch.setattr(registry._ENTRY_POINTS, "loaded", False)


@pytest.mark.parametrize("name", sorted(trajectory_types()))
def test_every_registered_trajectory_conforms(name):
    check_trajectory(trajectory_types()[name])


def _broken(base, sample, **attrs):
    """A frozen dataclass subclass of ``base`` whose sample is ``sample(pos, vel, acc, t)``."""
    body = {"sample": lambda self, t: sample(*base.sample(self, t), np.asarray(t, float)), **attrs}
    return dataclasses.dataclass(frozen=True)(type(f"Broken{base.__name__}", (base,), body))


@pytest.mark.parametrize("base", [FigureEight, Picking])
@pytest.mark.parametrize(
    "breakage, message",
    [
        (lambda p, v, a, t: (p, 1.01 * v, a), "velocity differs from the central difference"),
        (lambda p, v, a, t: (p, v, 1.01 * a), "acceleration differs from the central difference"),
        (lambda p, v, a, t: (p + 1e-6, v, a), "offset at t = 0"),
        (lambda p, v, a, t: (p[:-1], v, a), "shape"),
    ],
)
def test_the_checks_catch_a_broken_trajectory(base, breakage, message):
    with pytest.raises(AssertionError, match=message):
        check_trajectory(_broken(base, breakage))


def test_the_continuity_check_catches_an_acceleration_jump(clean_registry):
    """A line whose speed ramps linearly (constant acceleration, then none) is C¹, not C²: its
    velocity matches the differences of its position, but claiming C² fails."""

    def ramp(p, v, a, t):
        ta, speed = 2.0, 0.1
        s = np.where(t < ta, 0.5 * speed / ta * t**2, speed * (t - 0.5 * ta))
        ds = np.where(t < ta, speed / ta * t, speed)
        dds = np.where(t < ta, speed / ta, 0.0)
        u = np.array([1.0, 0.0])
        return np.outer(s, u), np.outer(ds, u), np.outer(dds, u)

    with pytest.raises(AssertionError, match="claims C\\^2 but its acceleration jumps"):
        check_trajectory(_broken(Line, ramp))
    check_trajectory(register_trajectory(_broken(Line, ramp, continuity=1, type="ramp-line")))


def test_the_round_trip_check_catches_a_lost_field(clean_registry):
    lossy = _broken(FigureEight, lambda p, v, a, t: (p, v, a), to_dict=lambda self: {"type": "figure-eight"})
    with pytest.raises(AssertionError, match="TOML round trip"):
        check_trajectory(lossy(period=10.0))


def test_register_trajectory_refuses_a_taken_type_or_a_non_trajectory(clean_registry):
    with pytest.raises(ModelError, match="FigureEight.type.*already registered"):
        register_trajectory(_broken(FigureEight, lambda p, v, a, t: (p, v, a)))
    with pytest.raises(ModelError, match="register_trajectory"):
        register_trajectory(dict)
    assert trajectory_types()["figure-eight"] is FigureEight


def test_an_unknown_type_names_the_registered_ones():
    with pytest.raises(ModelError, match="trajectory.type: must be one of .*'figure-eight'.*got 'spiral'"):
        trajectory_from_dict({"type": "spiral"})


def test_an_entry_point_is_read_when_its_type_is_first_asked_for(clean_registry, monkeypatch):
    plugin = types.ModuleType("plugin_trajectories")
    plugin.Slow = _broken(FigureEight, lambda p, v, a, t: (p, v, a), type="slow-eight")
    monkeypatch.setitem(sys.modules, "plugin_trajectories", plugin)
    eps = [EntryPoint("slow-eight", "plugin_trajectories:Slow", registry.ENTRY_POINT_GROUP)]
    seen = []
    monkeypatch.setattr(aerobalance.entry_points, "entry_points", lambda group: seen.append(group) or eps)
    assert trajectory_from_dict({"type": "figure-eight"}) == FigureEight()
    assert seen == []  # a built-in type does not read the entry points
    assert trajectory_from_dict({"type": "slow-eight", "period": 30.0}) == plugin.Slow(period=30.0)
    assert seen == [registry.ENTRY_POINT_GROUP]


def test_the_documented_user_trajectory_runs_in_a_scenario(clean_registry, monkeypatch):
    """docs/extending.md "Adding a trajectory", executed as written in a module of its own."""
    blocks = extending_section("Adding a trajectory")
    assert len(blocks) == 2
    module = types.ModuleType("my_trajectories")
    monkeypatch.setitem(sys.modules, "my_trajectories", module)
    exec(compile(blocks[0], "my_trajectories.py", "exec"), module.__dict__)
    assert trajectory_types()["circle"] is module.Circle
    exec(compile(blocks[1], "extending.md", "exec"), dict(vars(module)))
    # and it ends where it started: once round the circle, back at the start point at rest
    pos, vel, _ = module.Circle(radius=0.04).sample([0.0, 10.0])
    assert np.abs(pos[1]).max() < 1e-15 and np.abs(vel[1]).max() < 1e-15
    r = ab.simulate(ab.preset("sliding-battery", trajectory=module.Circle(radius=0.04)))
    assert r.termination == "completed"
    assert r["ee_y_des"].max() - r["ee_y_des"].min() == pytest.approx(0.08, abs=1e-6)
