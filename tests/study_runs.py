"""What the claim tests share: preset runs simulated once per test session, the claims' run
cache built on them, and the printed table of measured ratios (``pytest -s`` shows it)."""

from __future__ import annotations

import pytest

import aerobalance as ab
from aerobalance.claims import StudyRuns

_RUNS: dict = {}


def preset_run(name, duration, label="", completed=True, **changes) -> ab.Result:
    """``simulate(preset(name, duration=duration, **changes))``, once per test session.

    Runs are cached by the resolved scenario's hash, so two variants never share a run whatever
    their ``label`` (a readable name of the variant, shown when ``completed`` fails); ``duration``
    None keeps the preset's own trajectory (the picking presets). ``completed``: assert the run
    reached its end.
    """
    scenario = ab.preset(name, **changes) if duration is None else ab.preset(name, duration=duration, **changes)
    key = scenario.hash()
    if key not in _RUNS:
        _RUNS[key] = ab.simulate(scenario)
    result = _RUNS[key]
    assert not completed or result.termination == "completed", (name, duration, label, result.termination)
    return result


def study_runs(variants: dict | None = None) -> StudyRuns:
    """The claims' run cache on the session's runs; ``variants``: {preset: scenario changes}
    for a sensitivity study (the other presets run unchanged)."""
    variants = variants or {}

    def runner(name, period):
        return preset_run(
            name, period, "variant" if name in variants else "", completed=False, **variants.get(name, {})
        ).summary

    return StudyRuns(runner=runner)


_SHARED: list[StudyRuns] = []


def shared_study_runs() -> StudyRuns:
    """One claims run cache, with every study run, for the whole test session (the claim tests and
    the generated-documentation test read the same runs)."""
    if not _SHARED:
        _SHARED.append(study_runs().run_studies())
    return _SHARED[0]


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
