"""Scenario files written by 0.1.0 still load and give 0.1.0's numbers (the study's Euler scheme).

The fixtures under ``tests/fixtures/v0_1_0`` were written by ``tests/fixtures/make_v0_1_0.py``
at version 0.1.0 (commit 308d4db): every preset's scenario file and its t, x, y, roll and joint
columns (every 20th step and the last). Any later change to the loop, the laws or the start
solve must keep them to 1e-12 relative (of each column's largest magnitude).
"""

from pathlib import Path

import numpy as np
import pytest

import aerobalance as ab

HERE = Path(__file__).parent / "fixtures" / "v0_1_0"
RTOL = 1e-12


@pytest.mark.parametrize("path", sorted(HERE.glob("*.toml")), ids=lambda p: p.stem)
def test_a_0_1_0_scenario_file_gives_0_1_0_numbers(path):
    ref = np.load(path.with_suffix(".npz"))
    r = ab.simulate(ab.load(path))
    assert r.termination == str(ref["termination"])
    rows = ref["rows"]
    assert len(r.t) == rows[-1] + 1
    for name in ref.files:
        if name in ("termination", "rows"):
            continue
        got, want = r[name][rows], ref[name]
        scale = max(np.abs(want).max(), 1e-300)
        assert np.abs(got - want).max() <= RTOL * scale, name
