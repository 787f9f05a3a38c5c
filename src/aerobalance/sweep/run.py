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
    return run_sweeps([(spec, out_dir)], executor, workers, address, chunk_size, progress, plots)[0]


def run_sweeps(
    sweeps: list[tuple[SweepSpec, object]],
    executor: str = "local",
    workers: int | None = None,
    address: str | None = None,
    chunk_size: int | None = None,
    progress: bool = True,
    plots: bool = True,
    desc: str | None = None,
) -> list[SweepOutcome]:
    """:func:`run_sweep` for several (spec, folder) pairs in one pass of one executor: their
    chunks share the workers (one pool or one Ray session for all), each run is recorded in its
    own sweep's folder, and each sweep's tables are rebuilt from its record."""
    from tqdm import tqdm

    if executor not in ("local", "ray"):
        raise field_error("executor", "'local' or 'ray'", executor)
    workers = default_workers() if workers is None else workers
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise field_error("workers", ">= 1", workers)
    folders = [Path(out) for _, out in sweeps]
    locks = [FolderLock(out) for out in folders]  # one writer per record; a second sweep is told which process holds it
    records = [Record(out) for out in folders]
    runs = [spec.runs() for spec, _ in sweeps]
    todo = [
        [r for r in group if r.run_id not in record.finished(spec.metrics)]
        for group, record, (spec, _) in zip(runs, records, sweeps)
    ]
    pending = sum(map(len, todo))
    size = chunk_size or max(1, min(16, math.ceil(pending / (4 * workers))))
    chunks = [
        (g, [(r.index, r.run_id, r.values) for r in group[i : i + size]])
        for g, group in enumerate(todo)
        for i in range(0, len(group), size)
    ]
    group_of = {r.run_id: g for g, group in enumerate(todo) for r in group}
    job = Job(tuple(spec.base_dict for spec, _ in sweeps), tuple(spec.metrics for spec, _ in sweeps))
    invocations = [record.next_invocation() for record in records]
    stamp = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    for (spec, _), record, group, left, invocation in zip(sweeps, records, runs, todo, invocations):
        record.append(
            [
                {
                    "event": "start",
                    "invocation": invocation,
                    "sweep": spec.name,
                    "base_hash": spec.base_hash,
                    "total": len(group),
                    "pending": len(left),
                    "executor": executor,
                    "workers": workers,
                    "time": stamp,
                }
            ]
        )
    executing = local(chunks, job, workers) if executor == "local" else ray_tasks(chunks, job, workers, address)
    computed = [0] * len(sweeps)
    total = sum(map(len, runs))
    label = desc or (sweeps[0][0].name if len(sweeps) == 1 else f"{len(sweeps)} sweeps")
    with (
        executing as stream,
        tqdm(total=total, initial=total - pending, unit="run", desc=label, disable=not progress) as bar,
    ):
        for batch in stream:
            g = group_of[batch[0]["run_id"]]  # a chunk holds one sweep's runs
            for rec in batch:
                rec["invocation"] = invocations[g]
            records[g].append(batch)
            computed[g] += len(batch)
            bar.update(len(batch))
    outcomes = []
    for (spec, _), out, record, group, done, lock, invocation in zip(
        sweeps, folders, records, runs, computed, locks, invocations
    ):
        table = results_table(spec, record.finished(spec.metrics))
        files = write_table(table, out)
        (out / "sweep_base.toml").write_text(spec.base.to_toml())
        if plots:
            from ..plotting.sweep import sweep_figures

            files += sweep_figures(table, spec.paths, spec.metrics, out / "figures", title=spec.name)
        failed = sum(t == FAILED for t in table["termination"])
        lock.release()
        outcomes.append(SweepOutcome(table, files, len(group), done, failed, invocation))
    return outcomes
