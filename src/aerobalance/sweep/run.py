"""``run_sweep``: every run of a spec not yet recorded, then the tables and figures."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

from ..model import field_error
from ..outputs import FolderLock
from .executors import Job, default_workers, local, ray_tasks
from .outputs import results_table, write_table
from .record import Record
from .runs import FAILED
from .spec import SweepSpec


@dataclass
class SweepOutcome:
    """What :func:`run_sweep` did: the table (column → list), its files and the run counts."""

    table: dict[str, list]
    files: list[Path]
    total: int
    computed: int
    failed: int
    invocation: int


def run_sweep(
    spec: SweepSpec,
    out_dir,
    executor: str = "local",
    workers: int | None = None,
    address: str | None = None,
    chunk_size: int | None = None,
    progress: bool = True,
    plots: bool = True,
) -> SweepOutcome:
    """Run every run of ``spec`` not yet in ``out_dir``'s record, then rebuild the tables.

    Parameters
    ----------
    executor : {'local', 'ray'}
    workers : int, optional
        Processes (local) or CPUs of the local Ray instance; default all cores.
    address : str, optional
        Ray cluster address (``ray`` only); default a local instance.
    chunk_size : int, optional
        Runs per batch call; default up to 16, smaller so that every worker gets chunks.
    """
    from tqdm import tqdm

    if executor not in ("local", "ray"):
        raise field_error("executor", "'local' or 'ray'", executor)
    workers = default_workers() if workers is None else workers
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise field_error("workers", ">= 1", workers)
    out = Path(out_dir)
    lock = FolderLock(out)  # one writer per record; a second sweep is told which process holds it
    record = Record(out)
    runs = spec.runs()
    finished = record.finished(spec.metrics)
    todo = [r for r in runs if r.run_id not in finished]
    size = chunk_size or max(1, min(16, math.ceil(len(todo) / (4 * workers))))
    chunks = [[(r.index, r.run_id, r.values) for r in todo[i : i + size]] for i in range(0, len(todo), size)]
    job = Job(spec.base_dict, spec.metrics)
    invocation = record.next_invocation()
    record.append(
        [
            {
                "event": "start",
                "invocation": invocation,
                "sweep": spec.name,
                "base_hash": spec.base_hash,
                "total": len(runs),
                "pending": len(todo),
                "executor": executor,
                "workers": workers,
                "time": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            }
        ]
    )
    executing = local(chunks, job, workers) if executor == "local" else ray_tasks(chunks, job, workers, address)
    computed = 0
    with (
        executing as stream,
        tqdm(total=len(runs), initial=len(runs) - len(todo), unit="run", desc=spec.name, disable=not progress) as bar,
    ):
        for records in stream:
            for rec in records:
                rec["invocation"] = invocation
            record.append(records)
            computed += len(records)
            bar.update(len(records))
    table = results_table(spec, record.finished(spec.metrics))
    files = write_table(table, out)
    (out / "sweep_base.toml").write_text(spec.base.to_toml())
    if plots:
        from ..plotting.sweep import sweep_figures

        files += sweep_figures(table, spec.paths, spec.metrics, out / "figures", title=spec.name)
    failed = sum(t == FAILED for t in table["termination"])
    lock.release()
    return SweepOutcome(table, files, len(runs), computed, failed, invocation)
