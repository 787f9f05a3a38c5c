"""The outputs of a sweep: the results table (``results.csv``, ``results.parquet``) rebuilt from the record."""

from __future__ import annotations

import json
import math
from pathlib import Path

from ..tables import write_csv
from .spec import SweepSpec

TABLE = "results"


def results_table(spec: SweepSpec, finished: dict[str, dict]) -> dict[str, list]:
    """Columns ``run_id``, the parameter paths, the metrics, ``termination``, ``error``; one row
    per recorded run, in expansion order."""
    metrics = [m for m in spec.metrics if m != "termination"]
    cols = {"run_id": [], **{p: [] for p in spec.paths}, **{m: [] for m in metrics}, "termination": [], "error": []}
    for run in spec.runs():
        rec = finished.get(run.run_id)
        if rec is None:
            continue
        cols["run_id"].append(run.run_id)
        for p in spec.paths:
            cols[p].append(run.values[p])
        for m in metrics + ["termination"]:
            cols[m].append(rec["metrics"].get(m))
        cols["error"].append(rec.get("error", ""))
    return cols


def write_table(table: dict[str, list], out_dir) -> list[Path]:
    """``results.csv`` (floats written exactly, empty cells for missing values) and ``results.parquet``."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    out = Path(out_dir)
    names = list(table)
    csv_path = write_csv(
        [dict(zip(names, row)) for row in zip(*table.values())], out / f"{TABLE}.csv", [(k, k, None) for k in names]
    )
    pq_path = out / f"{TABLE}.parquet"
    arrays = {}
    for k, col in table.items():
        if any(isinstance(v, list) for v in col):
            col = [json.dumps(v) for v in col]
        elif any(isinstance(v, float) for v in col) and all(isinstance(v, (float, type(None))) for v in col):
            col = [math.nan if v is None else v for v in col]
        arrays[k] = col
    pq.write_table(pa.table(arrays), pq_path)
    return [csv_path, pq_path]
