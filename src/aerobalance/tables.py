"""The one table writer: rows of a command's results as CSV (full precision) and Markdown.

A table is a list of rows (dicts) and optionally its columns, ``(key, header, format)`` triples:
the CSV has the keys as headers and every value as Python writes it (floats exactly, empty cells
for None, lists as JSON); the Markdown has the headers and each value through its format
(``"{:.4g}"`` for floats by default), with ``—`` for a missing or NaN value. Every command that
writes a table writes it here (compare, pick, workspace, sweep, rs-study, validate, the report).
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

MISSING = "—"


def auto_columns(rows) -> tuple[tuple[str, str, str | None], ...]:
    """Every key of the rows, in first-seen order, as its own header with the default format."""
    keys = dict.fromkeys(k for r in rows for k in r)
    return tuple((k, k, None) for k in keys)


def text(value, fmt: str | None = None) -> str:
    """A value as shown: ``fmt`` applied (floats ``{:.4g}`` by default), ``—`` for None or NaN."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return MISSING
    if fmt is not None:
        return fmt.format(value)
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (list, tuple)):
        return " ".join(map(str, value))
    return str(value)


def cell(value, fmt: str | None = None) -> str:
    """One Markdown cell: :func:`text`, pipes escaped."""
    return text(value, fmt).replace("|", "\\|")


def header(columns) -> str:
    """The header and rule lines of a Markdown table (pipes in a header escaped, as in cells)."""
    return "| " + " | ".join(h.replace("|", "\\|") for _, h, _ in columns) + " |\n|" + "---|" * len(columns)


def row(values: dict, columns) -> str:
    """One Markdown table line (a command that prints rows as they come prints these)."""
    return "| " + " | ".join(cell(values.get(k), f) for k, _, f in columns) + " |"


def markdown(rows, columns=None) -> str:
    """A Markdown table (also readable on a terminal)."""
    columns = columns or auto_columns(rows)
    return "\n".join([header(columns)] + [row(r, columns) for r in rows]) + "\n"


def _csv_value(value):
    if value is None:
        return ""
    if isinstance(value, (list, tuple)):
        return json.dumps(list(value))
    return value


def write_csv(rows, path, columns=None) -> Path:
    """``path`` as CSV: the column keys as headers, full precision."""
    keys = [k for k, _, _ in (columns or auto_columns(rows))]
    path = Path(path)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(keys)
        w.writerows([_csv_value(r.get(k)) for k in keys] for r in rows)
    return path


def write_table(rows, out_dir, stem: str, columns=None, preamble: str = "") -> list[Path]:
    """Write ``<stem>.csv`` and ``<stem>.md`` (after ``preamble``) into ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    md = out / f"{stem}.md"
    md.write_text(preamble + markdown(rows, columns))
    return [write_csv(rows, out / f"{stem}.csv", columns), md]
