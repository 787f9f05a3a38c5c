"""Scenario files written by 0.1.0 still load and give 0.1.0's numbers (the study's Euler scheme).

The fixtures under ``tests/fixtures/v0_1_0`` were written by ``tests/fixtures/make_v0_1_0.py``
at version 0.1.0 (commit 308d4db): every preset's scenario file and its t, x, y, roll and joint
columns (every 20th step and the last). Any later change to the loop, the laws or the start
solve must keep them to 1e-12 of each column's largest magnitude, or to 1e-10 SI units (m, rad)
when that is larger.

On the machine that wrote them the numbers are the same bits. Across CPUs they differ by round-off:
numpy's vectorised sin and cos (the trajectory's samples) use AVX-512 code on one CPU and AVX2 code
on another, which differ in the last bit. The floor of 1e-10 keeps that round-off (≈ 1e-17 rad of
roll where a law balances exactly) from counting as a change, and rows where the stack's
condition number passes 1e3 (a run closing on its singular stop, which amplifies round-off without
bound) are compared by termination and length only.
"""

from pathlib import Path

import numpy as np
import pytest

import aerobalance as ab
from aerobalance.simulate import Runner, solve_start

HERE = Path(__file__).parent / "fixtures" / "v0_1_0"
RTOL = 1e-12
FLOOR = 1e-10  # m or rad
# a redundant arm's start is one point of a family (scipy's trf on more unknowns than equations,
# accepted to a residual of 1e-9): another BLAS lands elsewhere on it, so the loop runs from the
# fixture's own start and the start solve is checked to the start's own tolerance
START_TOL = 1e-8  # rad or m
COND_COMPARED = 1e3


@pytest.mark.parametrize("path", sorted(HERE.glob("*.toml")), ids=lambda p: p.stem)
def test_a_0_1_0_scenario_file_gives_0_1_0_numbers(path):
    ref = np.load(path.with_suffix(".npz"))
    scenario = ab.load(path)
    q0 = np.concatenate([np.zeros(3), [ref[j][0] for j in scenario.model.joint_names]])
    assert np.abs(solve_start(scenario) - q0).max() <= START_TOL
    r = Runner().result(scenario, q0)
    assert r.termination == str(ref["termination"])
    rows = ref["rows"]
    assert len(r.t) == rows[-1] + 1
    kept = r["cond"][rows] <= COND_COMPARED
    for name in ref.files:
        if name in ("termination", "rows"):
            continue
        got, want = r[name][rows][kept], ref[name][kept]
        assert np.abs(got - want).max() <= max(RTOL * np.abs(ref[name]).max(), FLOOR), name
