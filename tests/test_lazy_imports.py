"""A command imports only what it uses (issue 22 item 2).

Each command runs in a fresh interpreter (a module imported by an earlier test would hide a
regression), then lists which of the heavy optional modules ended up in ``sys.modules``.
``list`` and ``--help`` need no simulation at all (not even numba); ``run --no-plots`` needs the
compiled loop and nothing of plotting, validation, Parquet or Ray.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numba", "scipy.optimize", "matplotlib", "mujoco", "pinocchio", "pyarrow", "ray", "tqdm", "optuna")

PROBE = """
import json, sys
from aerobalance import cli
try:
    code = cli.main(sys.argv[1:])
except SystemExit as exc:  # --help exits
    code = exc.code
print(json.dumps({"code": code, "heavy": [m for m in HEAVY if m in sys.modules]}))
"""


def _heavy_imports(*argv) -> list[str]:
    done = subprocess.run(
        [sys.executable, "-c", f"HEAVY = {HEAVY!r}\n{PROBE}", *argv],
        capture_output=True,
        text=True,
        timeout=600,
        check=True,
    )
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["code"] == 0, done.stderr
    return report["heavy"]


@pytest.mark.parametrize("argv", [["list"], ["--help"], ["run", "--help"], ["sweep", "--help"]])
def test_listing_and_help_import_nothing_heavy(argv):
    assert _heavy_imports(*argv) == []


def _run_no_plots(tmp_path) -> list[str]:
    # a 1 s figure-eight spins the joints past their limits: accepted, this test is about imports
    argv = ("run", "initial-2r", "--duration", "1", "--no-plots", "--allow-violations", "--out", str(tmp_path))
    heavy = _heavy_imports(*argv)
    assert (tmp_path / "timeseries.csv").is_file()
    return heavy


def test_run_without_plots_imports_nothing_it_does_not_use(tmp_path):
    assert [m for m in _run_no_plots(tmp_path) if m not in ("numba", "scipy.optimize")] == []


@pytest.mark.xfail(
    strict=True,
    reason="solve_start solves with scipy.optimize.least_squares (importing "
    "scipy.optimize costs ≈ 0.3 s after numba); drop this mark when the start solve does without",
)
def test_run_without_plots_does_not_import_scipy_optimize(tmp_path):
    assert "scipy.optimize" not in _run_no_plots(tmp_path)
