"""Where the chunks of a sweep run: a local process pool (or in process) and Ray."""

from __future__ import annotations

import itertools
import os
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass

from ..model.core import ModelError
from .runs import run_chunk


def _watch_parent() -> None:
    """Worker initializer: exit when the sweep process dies (even by SIGKILL), not run on orphaned."""
    parent = os.getppid()

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _start_method() -> str:
    """``fork`` where it is safe (POSIX, no other thread in this process), so the workers start
    with every module imported and the compiled code loaded; else ``spawn``. (The compiled loop
    starts no threads of its own: batches run in plain threads, :func:`simulate.run_batch`.)"""
    import multiprocessing

    if "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1:
        return "fork"
    return "spawn"


class _InFlight:
    """Chunks kept submitted to an executor, ``count`` at a time, the first ones at once (so a
    local pool starts its workers before any progress bar's thread); iterating yields each
    chunk's records as it finishes. ``wait(pending)`` → (finished, still pending)."""

    def __init__(self, chunks, count: int, submit, wait, collect):
        self.todo = iter(chunks)
        self.submit, self.wait, self.collect = submit, wait, collect
        self.pending = [submit(chunk) for chunk in itertools.islice(self.todo, count)]

    def __iter__(self):
        while self.pending:
            done, pending = self.wait(self.pending)
            self.pending = list(pending)
            for item in done:
                self.pending += [self.submit(chunk) for chunk in itertools.islice(self.todo, 1)]
                yield self.collect(item)


@contextmanager
def local(chunks, job, workers: int):
    """Each chunk's records as it finishes: in process for one worker, else a process pool
    (started here, before any progress bar's thread, see :func:`_start_method`)."""
    workers = min(workers, len(chunks))
    if workers <= 1:
        yield (job(chunk) for chunk in chunks)
        return
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait

    ctx = multiprocessing.get_context(_start_method())
    with ProcessPoolExecutor(workers, mp_context=ctx, initializer=_watch_parent) as pool:
        yield _InFlight(
            chunks,
            2 * workers,
            lambda chunk: pool.submit(*job.args(chunk)),
            lambda pending: wait(pending, return_when=FIRST_COMPLETED),
            Future.result,
        )


@contextmanager
def ray_tasks(chunks, job, workers: int, address: str | None):
    """Each chunk's records as it finishes, from Ray tasks (a cluster at ``address``, or a
    local Ray instance of ``workers`` CPUs)."""
    try:
        import ray
    except ImportError:
        raise ModelError("executor: 'ray' needs the sweep extra (pip install 'aerobalance[sweep]')") from None
    started = not ray.is_initialized()
    if started:
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    try:
        task = ray.remote(num_cpus=1)(run_chunk)
        bases = [ray.put(b) for b in job.bases]  # each base once in Ray's object store
        in_flight = 2 * max(workers, int(ray.cluster_resources().get("CPU", workers)))
        yield _InFlight(
            chunks,
            in_flight,
            lambda chunk: task.remote(bases[chunk[0]], chunk[1], job.metrics[chunk[0]]),
            lambda pending: ray.wait(pending, num_returns=1),
            ray.get,
        )
    finally:
        if started:
            ray.shutdown()


@dataclass(frozen=True)
class Job:
    """The runs of one or more sweeps: a chunk is (sweep index, [(index, run id, values), …]),
    run on that sweep's base scenario for its metrics."""

    bases: tuple[dict, ...]
    metrics: tuple[tuple[str, ...], ...]

    @classmethod
    def single(cls, base_dict: dict, metrics) -> Job:
        return cls((base_dict,), (tuple(metrics),))

    def args(self, chunk):
        group, runs = chunk
        return (run_chunk, self.bases[group], runs, self.metrics[group])

    def __call__(self, chunk):
        fn, *args = self.args(chunk)
        return fn(*args)


def default_workers() -> int:
    """All the cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1
