"""The one table writer (aerobalance.tables): CSV at full precision, Markdown through formats."""

import csv
import math

from aerobalance.tables import markdown, write_table

ROWS = [
    {"name": "a|b", "x": 0.1 + 0.2, "n": 3, "gone": None, "js": ["q1", "q2"]},
    {"name": "c", "x": math.nan, "n": 4, "gone": 1.5, "js": []},
]
COLUMNS = (
    ("name", "name", None),
    ("x", "x (m)", "{:.2f}"),
    ("n", "n", None),
    ("gone", "gone", None),
    ("js", "joints", None),
)


def test_csv_keeps_every_float_exactly_and_leaves_missing_cells_empty(tmp_path):
    csv_path, md_path = write_table(ROWS, tmp_path / "out", "t", COLUMNS, preamble="# T\n\n")
    with open(csv_path) as fh:
        back = list(csv.DictReader(fh))
    assert list(back[0]) == ["name", "x", "n", "gone", "js"]
    assert float(back[0]["x"]) == 0.1 + 0.2 and back[0]["gone"] == "" and back[0]["js"] == '["q1", "q2"]'
    assert math.isnan(float(back[1]["x"])) and float(back[1]["gone"]) == 1.5
    assert md_path.read_text() == "# T\n\n" + markdown(ROWS, COLUMNS)


def test_markdown_formats_escapes_pipes_and_marks_missing_values():
    assert markdown(ROWS, COLUMNS).splitlines() == [
        "| name | x (m) | n | gone | joints |",
        "|---|---|---|---|---|",
        "| a\\|b | 0.30 | 3 | — | q1 q2 |",
        "| c | — | 4 | 1.5 |  |",
    ]
    # without columns: every key, floats to 4 significant digits
    assert markdown([{"k": 2 / 3}]).splitlines()[2] == "| 0.6667 |"
