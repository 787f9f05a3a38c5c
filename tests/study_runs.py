"""What the claim tests share: preset runs simulated once per test session, and the printed
table of measured ratios (``pytest -s`` shows it)."""

from __future__ import annotations

import pytest

import aerobalance as ab

_RUNS: dict = {}


def preset_run(name, duration, label="", completed=True, **changes) -> ab.Result:
    """``simulate(preset(name, duration=duration, **changes))``, once per (name, duration, label):
    the label names a variant so that each is cached apart. ``completed``: assert it ran to the end."""
    key = (name, duration, label)
    if key not in _RUNS:
        _RUNS[key] = ab.simulate(ab.preset(name, duration=duration, **changes))
    result = _RUNS[key]
    assert not completed or result.termination == "completed", (key, result.termination)
    return result


class RatioTable:
    """Collects (claim, duration, quantity, ours, study) rows and prints them at module end."""

    def __init__(self, width: int = 50):
        self.width = width
        self.rows: list[tuple] = []

    def record(self, claim, duration, quantity, ours, study):
        self.rows.append((claim, duration, quantity, ours, study))
        print(f"{claim} ({duration:.0f} s) {quantity}: {ours:.4g} (study: {study})")
        return ours

    def dump(self):
        w = self.width
        print(f"\n claim  T (s)  {'quantity':<{w}s}  {'ours':<11s}  study")
        for claim, duration, quantity, ours, study in self.rows:
            print(f" {claim:<5s}  {duration:5.0f}  {quantity:<{w}s}  {ours:<11.4g}  {study}")

    def fixture(self):
        """A module-scoped autouse fixture that prints the table once the module's tests have run."""
        @pytest.fixture(scope="module", autouse=True)
        def ratio_table():
            yield
            self.dump()
        return ratio_table
