"""``aerobalance bench --process`` (issue 22): its plumbing, not its figures (speed is measured
by the benchmark itself, never asserted by a test)."""

from __future__ import annotations

import json

from aerobalance import cli
from aerobalance.process_bench import TARGETS, markdown


def test_process_bench_writes_json_and_the_markdown_table(tmp_path, capsys):
    path = tmp_path / "bench.json"
    assert cli.main(["bench", "--process", "--only", "help,list", "--repeat", "1", "--json", str(path)]) == 0
    result = json.loads(path.read_text())
    assert {"cpu", "cores", "python", "numba", "load_average_1min"} <= set(result["machine"])
    assert list(result["targets"]) == ["list", "help"]  # in the table's order, whatever --only says
    for row in result["targets"].values():
        assert len(row["runs_s"]) == 1 and row["median_s"] == row["runs_s"][0] > 0
        assert row["reference_ratio"] == row["median_s"] / row["reference_s"] and len(row["reference_runs_s"]) == 1
    table = capsys.readouterr().out
    assert table == markdown(result)
    assert "| `--help` |" in table and 'python -c "import numpy, numba"' in table


def test_process_bench_names_the_targets_it_knows(capsys):
    assert cli.main(["bench", "--process", "--only", "lsit"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "lsit" in err
    assert all(t.key in err for t in TARGETS)
