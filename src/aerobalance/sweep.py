"""Design sweeps: any scenario field over values, ranges or random samples, run in batches (DESIGN §6).

A sweep is a TOML file::

    name = "rs-study"                    # optional (default: the file's stem)
    base = "sliding-battery"             # a preset, or a scenario .toml (relative to this file)
    duration = 19                        # optional: the preset's figure-eight period, s
    mode = "grid"                        # "grid" (Cartesian product, default) or "zip"
    metrics = ["max_abs_roll_deg", "termination"]   # summary keys (nested: "joint_range.qc[1]")

    [[parameters]]
    path = "model.bodies.battery.joint.origin[1]"   # a field of Scenario.to_dict()
    values = [0.06, 0.03, 0.0]           # or range = {start, stop, num} (linspace)
                                         # or random = {low, high, n, seed} (uniform)

A parameter is applied by editing the base scenario's dict form and rebuilding it with
:func:`aerobalance.scenario.scenario_from_dict`, so every run is validated like a scenario file
and a bad value names its field. Runs are grouped into chunks, each simulated run by run
(exactly as :func:`aerobalance.simulate.simulate` would) in a process pool (``local``; forked
from this process where that is safe, so workers start with the compiled code loaded) or on Ray
(``ray``). Every finished run is appended to
``runs.jsonl`` in the output folder (flushed and fsynced), keyed by a run id that hashes the base
scenario and the run's values, so an interrupted sweep resumes where it stopped and the tables
``results.csv`` and ``results.parquet`` are always rebuilt from that record.
"""

from __future__ import annotations

import copy
import csv
import difflib
import hashlib
import itertools
import json
import math
import os
import re
import threading
import time
import tomllib
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .model import check_keys, field_error
from .model.core import ModelError

DEFAULT_METRICS = ("max_abs_roll_deg", "max_abs_dx", "max_abs_dy", "ee_max_error", "termination")
MODES = ("grid", "zip")
RECORD = "runs.jsonl"
TABLE = "results"
FAILED = "error"  # termination of a run that could not be built, started or simulated
_SPEC_KEYS = {"name", "description", "base", "duration", "mode", "metrics", "parameters"}
_SOURCES = ("values", "range", "random")
_SEGMENT = re.compile(r"^([^\[\]]+)((?:\[\d+\])*)$")


# --- addressing a field of the scenario's dict form -------------------------------------------------
def parse_path(path: str, field: str = "path") -> tuple:
    """``"model.bodies.battery.joint.origin[1]"`` → ``("model", "bodies", …, "origin", 1)``."""
    if not isinstance(path, str) or not path:
        raise field_error(field, "a dotted path such as 'controller.roll.kp'", path)
    tokens = []
    for segment in path.split("."):
        m = _SEGMENT.match(segment)
        if not m:
            raise field_error(field, "dotted keys with optional [index] suffixes", path)
        tokens.append(m.group(1))
        tokens += [int(i) for i in re.findall(r"\[(\d+)\]", m.group(2))]
    return tuple(tokens)


def _walk(d, tokens, path: str, field: str):
    """The container holding the addressed field, and its key; errors name the nearest keys."""
    node, where = d, ""
    for i, tok in enumerate(tokens):
        last = i == len(tokens) - 1
        if isinstance(tok, int):
            if not isinstance(node, list) or tok >= len(node):
                n = len(node) if isinstance(node, list) else 0
                raise field_error(field, f"a valid index ({where} has {n} items)", path)
        elif not isinstance(node, dict) or tok not in node:
            keys = sorted(node) if isinstance(node, dict) else []
            near = difflib.get_close_matches(tok, keys, n=3, cutoff=0.5)
            hint = f"nearest: {', '.join(near)}; " if near else ""
            raise field_error(field, f"a field of the base scenario ('{tok}' is not in "
                              f"{where or 'the scenario'}; {hint}valid: {', '.join(keys) or 'none'})", path)
        if last:
            return node, tok
        node = node[tok]
        where = f"{where}[{tok}]" if isinstance(tok, int) else (f"{where}.{tok}" if where else tok)


def _kind(value) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list) and all(not isinstance(v, (dict, list)) for v in value):
        return f"a list of {len(value)}"
    return "a table"


def _same_kind(current, value) -> bool:
    if _kind(current) != _kind(value):
        return False
    return not isinstance(value, list) or all(_kind(a) == _kind(b) for a, b in zip(current, value))


# --- the specification ----------------------------------------------------------------------------
@dataclass(frozen=True)
class Parameter:
    """One swept field: its dict-form path and the values it takes (expanded)."""

    path: str
    values: tuple


@dataclass(frozen=True)
class Run:
    """One point of the sweep: its position in the expansion, id and {path: value}."""

    index: int
    run_id: str
    values: dict


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep (see the module docstring for the TOML form).

    Attributes
    ----------
    base : Scenario
        The resolved base scenario; ``base_dict`` is its ``to_dict()``.
    parameters : tuple of Parameter
    mode : {'grid', 'zip'}
    metrics : tuple of str
        Summary keys collected per run (``termination`` is always a column).
    """

    name: str
    base: object
    base_dict: dict
    parameters: tuple[Parameter, ...]
    mode: str = "grid"
    metrics: tuple[str, ...] = DEFAULT_METRICS
    description: str = ""

    @property
    def base_hash(self) -> str:
        return self.base.hash()

    @property
    def paths(self) -> tuple[str, ...]:
        return tuple(p.path for p in self.parameters)

    def runs(self) -> list[Run]:
        """Every run in expansion order (grid: the first parameter varies slowest)."""
        columns = [p.values for p in self.parameters]
        combos = itertools.product(*columns) if self.mode == "grid" else zip(*columns)
        base = self.base_hash
        return [Run(i, run_id(base, self.paths, combo), dict(zip(self.paths, combo)))
                for i, combo in enumerate(combos)]

    def scenario(self, values: dict):
        """The base scenario with ``{path: value}`` applied, validated by ``scenario_from_dict``."""
        return build_scenario(self.base_dict, values)


def run_id(base_hash: str, paths, values) -> str:
    """16 hex digits of SHA-256 over the base scenario's hash and the run's (path, value) pairs."""
    text = json.dumps({"base": base_hash, "values": [[p, v] for p, v in zip(paths, values)]})
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def build_scenario(base_dict: dict, values: dict):
    """Apply ``{path: value}`` to a copy of a scenario dict and rebuild the scenario from it."""
    from .scenario import scenario_from_dict
    d = copy.deepcopy(base_dict)
    for path, value in values.items():
        node, key = _walk(d, parse_path(path), path, "path")
        node[key] = list(value) if isinstance(value, (list, tuple)) else value
    return scenario_from_dict(d)


def _number(field: str, value, integer=False):
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or (not integer and not math.isfinite(value)):
        raise field_error(field, "an integer" if integer else "a finite number", value)
    return value


def _expand(field: str, d: dict, current) -> tuple:
    """The values of one ``[[parameters]]`` table, checked against the field's current value."""
    given = [k for k in _SOURCES if k in d]
    if len(given) != 1:
        raise field_error(field, f"exactly one of {', '.join(_SOURCES)}", given or None)
    source = given[0]
    if source == "values":
        values = d["values"]
        if not isinstance(values, list) or not values:
            raise field_error(f"{field}.values", "a non-empty list", values)
        for i, v in enumerate(values):
            if not _same_kind(current, v):
                raise field_error(f"{field}.values[{i}]", f"{_kind(current)} like the base value {current!r}", v)
        return tuple(float(v) if _kind(v) == "a number" else v for v in values)
    if _kind(current) != "a number":
        raise field_error(f"{field}.{source}", f"values = [...] for a field that is {_kind(current)}", d[source])
    table = d[source]
    keys = ("start", "stop", "num") if source == "range" else ("low", "high", "n", "seed")
    check_keys(f"{field}.{source}", table, set(keys))
    for k in keys[:-1] if source == "random" else keys:
        if k not in table:
            raise field_error(f"{field}.{source}.{k}", "given", None)
    count = keys[2]
    n = _number(f"{field}.{source}.{count}", table[count], integer=True)
    if n <= 0:
        raise field_error(f"{field}.{source}.{count}", "an integer >= 1 (the range is empty)", n)
    a = _number(f"{field}.{source}.{keys[0]}", table[keys[0]])
    b = _number(f"{field}.{source}.{keys[1]}", table[keys[1]])
    if source == "range":
        return tuple(float(v) for v in np.linspace(a, b, n))
    if not a < b:
        raise field_error(f"{field}.random", "low < high", [a, b])
    seed = _number(f"{field}.random.seed", table.get("seed", 0), integer=True)
    return tuple(float(v) for v in np.random.default_rng(seed).uniform(a, b, n))


def _base_scenario(base, duration, root: Path):
    from .presets import preset, preset_names
    from .scenario import load
    if duration is not None and (isinstance(duration, bool) or not isinstance(duration, (int, float))
                                 or duration <= 0):
        raise field_error("duration", "> 0 s", duration)
    if not isinstance(base, str) or not base:
        raise field_error("base", f"a preset ({', '.join(preset_names())}) or a scenario .toml path", base)
    if base in preset_names():
        return preset(base, duration=float(duration or 19.0))
    path = Path(base) if Path(base).is_absolute() else root / base
    if not path.exists():
        raise field_error("base", f"a preset ({', '.join(preset_names())}) or an existing scenario file", base)
    scenario = load(path)
    return scenario.replace(duration=float(duration)) if duration else scenario


def flatten(summary: dict, prefix: str = "") -> dict:
    """Scalar leaves of a summary by path: ``max_joint_speed.q1``, ``joint_range.qc[1]``."""
    out = {}
    for k, v in summary.items():
        name = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            out.update(flatten(v, name))
        elif isinstance(v, list):
            out.update({f"{name}[{i}]": x for i, x in enumerate(v) if not isinstance(x, (list, dict))})
        else:
            out[name] = v
    return out


def summary_keys(scenario) -> list[str]:
    """The scalar summary keys a run of ``scenario`` reports (from a 10-step probe run)."""
    from .simulate import simulate
    return list(flatten(simulate(scenario.replace(duration=10 * scenario.dt)).summary))


def spec_from_dict(d: dict, root: Path = Path("."), name: str = "sweep") -> SweepSpec:
    """Validate a sweep table; ``root`` is the folder a relative ``base`` path is read from."""
    check_keys("sweep", d, _SPEC_KEYS)
    if "base" not in d:
        raise field_error("base", "a preset name or a scenario .toml path", None)
    base = _base_scenario(d["base"], d.get("duration"), Path(root))
    base_dict = base.to_dict()
    mode = d.get("mode", "grid")
    if mode not in MODES:
        raise field_error("mode", f"one of {', '.join(MODES)}", mode)
    tables = d.get("parameters")
    if not isinstance(tables, list) or not tables:
        raise field_error("parameters", "at least one [[parameters]] table", tables)
    params = []
    for i, t in enumerate(tables):
        field = f"parameters[{i}]"
        check_keys(field, t, {"path", *_SOURCES})
        if "path" not in t:
            raise field_error(f"{field}.path", "a dotted path such as 'controller.roll.kp'", None)
        path = t["path"]
        node, key = _walk(base_dict, parse_path(path, f"{field}.path"), path, f"{field}.path")
        if _kind(node[key]) == "a table":
            raise field_error(f"{field}.path", "a number, string, boolean or list field (not a table)", path)
        if path in [p.path for p in params]:
            raise field_error(f"{field}.path", "a field not swept by another [[parameters]] table", path)
        params.append(Parameter(path, _expand(field, t, node[key])))
    if mode == "zip" and len({len(p.values) for p in params}) > 1:
        raise field_error("mode", "'grid' or parameters of equal length for 'zip'",
                          {p.path: len(p.values) for p in params})
    metrics = d.get("metrics", list(DEFAULT_METRICS))
    if not isinstance(metrics, list) or not metrics or not all(isinstance(m, str) for m in metrics):
        raise field_error("metrics", "a non-empty list of summary keys", metrics)
    known = summary_keys(base)
    for i, m in enumerate(metrics):
        if m not in known:
            near = difflib.get_close_matches(m, known, n=3, cutoff=0.5)
            raise field_error(f"metrics[{i}]", f"a scalar summary key (nearest: {', '.join(near) or 'none'}; "
                              f"valid: {', '.join(known)})", m)
    if "termination" not in metrics:
        metrics = metrics + ["termination"]
    return SweepSpec(name=d.get("name", name), base=base, base_dict=base_dict, parameters=tuple(params),
                     mode=mode, metrics=tuple(dict.fromkeys(metrics)), description=d.get("description", ""))


def load_spec(path) -> SweepSpec:
    """Read and validate a sweep TOML file."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"sweep file {path} does not exist")
    try:
        d = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise field_error(str(path), "valid TOML", str(exc)) from None
    return spec_from_dict(d, path.parent, path.stem)


# --- running a chunk (in a worker process, a Ray task or in process) ---------------------------------
_STARTS: dict[tuple, np.ndarray] = {}  # balanced starts of this process, by what they depend on
_START_CACHE_SIZE = 4096


def _start(scenario) -> np.ndarray:
    """:func:`solve_start`, cached on the fields it reads (runs that only change gains share it)."""
    from .simulate import solve_start
    key = (scenario.model, scenario.laws, scenario.start, scenario.bodies, scenario.ee_point)
    if key not in _STARTS:
        if len(_STARTS) >= _START_CACHE_SIZE:
            _STARTS.pop(next(iter(_STARTS)))
        _STARTS[key] = solve_start(scenario)
    return _STARTS[key]


def clear_start_cache() -> None:
    """Forget this process's balanced starts (a benchmark times the start solve afresh)."""
    _STARTS.clear()


class RunPath:
    """How a sweep simulates one run: :func:`aerobalance.simulate.simulate`'s steps, into one log
    buffer reused across runs, with inverse dynamics only when a wanted metric reads it (the
    state does not depend on it). ``lap(stage)`` is called after each stage (build, start,
    compile, kernel, summary): the benchmark times them there."""

    def __init__(self, metrics):
        from .results import DYNAMICS_METRICS
        self.dynamics = any(m in DYNAMICS_METRICS for m in metrics)
        self.buffer = np.empty(0)

    def summary(self, base_dict: dict, values: dict, lap=lambda stage: None) -> dict:
        """The flattened summary of the base scenario with ``values`` applied."""
        from . import kernel as K
        from .results import Result
        from .simulate import compile_scenario, log_shape, run_compiled
        scenario = build_scenario(base_dict, values)
        lap("build")
        q0 = _start(scenario)
        lap("start")
        compiled = compile_scenario(scenario, q0, inverse_dynamics=self.dynamics)
        size = math.prod(log_shape(compiled))
        if self.buffer.size < size:
            self.buffer = np.empty(size)
        lap("compile")
        data, cause, detail, cond = run_compiled(compiled, self.buffer)
        lap("kernel")
        result = Result.from_log(scenario, q0, data, K.CAUSES[cause], detail, cond, self.dynamics)
        lap("summary")
        return flatten(result.summary)


def run_chunk(base_dict: dict, runs: list[tuple[int, str, dict]], metrics: tuple[str, ...]) -> list[dict]:
    """Simulate a chunk of runs (:class:`RunPath`) and return their records, one dict per run.

    ``runs`` holds (index, run id, {path: value}). A run that cannot be built, started or
    simulated gets termination ``'error'`` and its message; it never stops the chunk.
    """
    path = RunPath(metrics)
    records = []
    for index, rid, values in runs:
        rec = {"run_id": rid, "index": index, "values": values, "metrics": {}, "error": ""}
        records.append(rec)
        try:  # a failed run is recorded with its cause, whatever it is
            summary = path.summary(base_dict, values)
            rec["metrics"] = {m: _metric(summary.get(m)) for m in metrics}
        except Exception as exc:
            _fail(rec, exc, metrics)
    return records


def _metric(value):
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, float, np.floating, np.integer)):
        return float(value)
    return value


def _fail(rec: dict, exc: Exception, metrics) -> None:
    rec["metrics"] = {m: None for m in metrics}
    rec["metrics"]["termination"] = FAILED
    message = str(exc) if isinstance(exc, ModelError) else f"{type(exc).__name__}: {exc}"
    rec["error"] = message.splitlines()[0] if message else type(exc).__name__


# --- the record -----------------------------------------------------------------------------------
class Record:
    """The append-only JSON-lines record of a sweep folder (``runs.jsonl``).

    Each finished run is one line, flushed and fsynced before the next chunk is recorded, so a
    SIGKILL loses at most the runs in flight. A torn last line (killed mid-write) is ignored on
    reading and closed by a newline before the next append.
    """

    def __init__(self, folder):
        self.path = Path(folder) / RECORD

    def lines(self) -> list[dict]:
        if not self.path.exists():
            return []
        out = []
        for line in self.path.read_text().splitlines():
            try:
                item = json.loads(line)
            except json.JSONDecodeError:
                continue
            if isinstance(item, dict):
                out.append(item)
        return out

    def finished(self, metrics) -> dict[str, dict]:
        """{run id: latest record} of the runs that recorded every wanted metric."""
        done = {}
        for item in self.lines():
            if "run_id" in item and all(m in item.get("metrics", {}) for m in metrics):
                done[item["run_id"]] = item
        return done

    def append(self, items: list[dict]) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        torn = False
        if self.path.exists() and self.path.stat().st_size > 0:
            with open(self.path, "rb") as fh:
                fh.seek(-1, os.SEEK_END)
                torn = fh.read(1) != b"\n"
        with open(self.path, "a") as fh:
            if torn:
                fh.write("\n")
            for item in items:
                fh.write(json.dumps(item) + "\n")
            fh.flush()
            os.fsync(fh.fileno())

    def next_invocation(self) -> int:
        return 1 + max((item.get("invocation", 0) for item in self.lines()), default=0)


# --- executors ------------------------------------------------------------------------------------
def _watch_parent() -> None:
    """Worker initializer: exit when the sweep process dies (even by SIGKILL), not run on orphaned."""
    parent = os.getppid()

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _start_method() -> str:
    """``fork`` where it is safe (POSIX, no numba worker threads and no other thread in this
    process), so the workers start with every module imported and the compiled code loaded;
    else ``spawn`` (numba's threading layers are not all safe across fork)."""
    import multiprocessing

    from numba.np.ufunc import parallel
    if ("fork" in multiprocessing.get_all_start_methods() and not parallel._is_initialized
            and threading.active_count() == 1):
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
def _local(chunks, job, workers: int):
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
        yield _InFlight(chunks, 2 * workers, lambda chunk: pool.submit(*job.args(chunk)),
                        lambda pending: wait(pending, return_when=FIRST_COMPLETED), Future.result)


@contextmanager
def _ray(chunks, job, workers: int, address: str | None):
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
        base = ray.put(job.base_dict)
        in_flight = 2 * max(workers, int(ray.cluster_resources().get("CPU", workers)))
        yield _InFlight(chunks, in_flight, lambda chunk: task.remote(base, chunk, job.metrics),
                        lambda pending: ray.wait(pending, num_returns=1), ray.get)
    finally:
        if started:
            ray.shutdown()


@dataclass(frozen=True)
class _Job:
    base_dict: dict
    metrics: tuple

    def args(self, chunk):
        return (run_chunk, self.base_dict, chunk, self.metrics)

    def __call__(self, chunk):
        return run_chunk(self.base_dict, chunk, self.metrics)


def default_workers() -> int:
    """All the cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


@dataclass
class SweepOutcome:
    """What :func:`run_sweep` did: the table (column → list), its files and the run counts."""

    table: dict[str, list]
    files: list[Path]
    total: int
    computed: int
    failed: int
    invocation: int


def run_sweep(spec: SweepSpec, out_dir, executor: str = "local", workers: int | None = None,
              address: str | None = None, chunk_size: int | None = None, progress: bool = True,
              plots: bool = True) -> SweepOutcome:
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
    out.mkdir(parents=True, exist_ok=True)
    record = Record(out)
    runs = spec.runs()
    finished = record.finished(spec.metrics)
    todo = [r for r in runs if r.run_id not in finished]
    size = chunk_size or max(1, min(16, math.ceil(len(todo) / (4 * workers))))
    chunks = [[(r.index, r.run_id, r.values) for r in todo[i:i + size]] for i in range(0, len(todo), size)]
    job = _Job(spec.base_dict, spec.metrics)
    invocation = record.next_invocation()
    record.append([{"event": "start", "invocation": invocation, "sweep": spec.name, "base_hash": spec.base_hash,
                    "total": len(runs), "pending": len(todo), "executor": executor, "workers": workers,
                    "time": time.strftime("%Y-%m-%dT%H:%M:%S%z")}])
    executing = _local(chunks, job, workers) if executor == "local" else _ray(chunks, job, workers, address)
    computed = 0
    with executing as stream, tqdm(total=len(runs), initial=len(runs) - len(todo), unit="run",
                                   desc=spec.name, disable=not progress) as bar:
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
        from .plotting.sweep import sweep_figures
        files += sweep_figures(table, spec.paths, spec.metrics, out / "figures", title=spec.name)
    failed = sum(t == FAILED for t in table["termination"])
    return SweepOutcome(table, files, len(runs), computed, failed, invocation)


# --- the tables -----------------------------------------------------------------------------------
def results_table(spec: SweepSpec, finished: dict[str, dict]) -> dict[str, list]:
    """Columns ``run_id``, the parameter paths, the metrics, ``termination``, ``error``; one row
    per recorded run, in expansion order."""
    metrics = [m for m in spec.metrics if m != "termination"]
    cols = {"run_id": [], **{p: [] for p in spec.paths}, **{m: [] for m in metrics}, "termination": [],
            "error": []}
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


def _cell(v):
    if isinstance(v, list):
        return json.dumps(v)
    return "" if v is None else v


def write_table(table: dict[str, list], out_dir) -> list[Path]:
    """``results.csv`` (floats written exactly, empty cells for missing values) and ``results.parquet``."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    out = Path(out_dir)
    names = list(table)
    csv_path, pq_path = out / f"{TABLE}.csv", out / f"{TABLE}.parquet"
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        w.writerows(zip(*[[_cell(v) for v in table[k]] for k in names]))
    arrays = {}
    for k, col in table.items():
        if any(isinstance(v, list) for v in col):
            col = [json.dumps(v) for v in col]
        elif any(isinstance(v, float) for v in col) and all(isinstance(v, (float, type(None))) for v in col):
            col = [math.nan if v is None else v for v in col]
        arrays[k] = col
    pq.write_table(pa.table(arrays), pq_path)
    return [csv_path, pq_path]
