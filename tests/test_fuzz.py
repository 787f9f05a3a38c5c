"""Property tests (Hypothesis) of bad input: generated scenario files and CLI arguments end in a
clear one-line error or in a run with a named cause and honest outputs; never a traceback, a hang,
or an invalid value accepted (issue 17). The generators and the classification are in
``tests/fuzz/cases.py``; the long campaign behind docs/reliability.md is ``tests/fuzz/campaign.py``.

A few hundred cases here (each runs 20 steps); ``AEROBALANCE_FUZZ_EXAMPLES`` raises the count.
"""

from __future__ import annotations

import os

from fuzz.cases import classify, clean, cli_cases, scenario_cases
from hypothesis import HealthCheck, Phase, given, settings

EXAMPLES = int(os.environ.get("AEROBALANCE_FUZZ_EXAMPLES", "150"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    database=None,
    derandomize=True,
    phases=[Phase.explicit, Phase.generate],
    suppress_health_check=list(HealthCheck),
)


def _assert_clean(case, tmp_path_factory):
    root = tmp_path_factory.mktemp("case")
    try:
        outcome, detail = classify(case, root)
    finally:
        clean(root)
    assert outcome in ("clear error", "ran"), f"{outcome}: {detail} [{case.what}]"


@FUZZ
@given(case=scenario_cases())
def test_generated_scenario_files_end_cleanly(case, tmp_path_factory):
    _assert_clean(case, tmp_path_factory)


@FUZZ
@given(case=cli_cases())
def test_generated_cli_arguments_end_cleanly(case, tmp_path_factory):
    _assert_clean(case, tmp_path_factory)
