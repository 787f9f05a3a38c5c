"""Running the runs of a sweep: a chunk at a time, in a worker process, a Ray task or in process."""

from __future__ import annotations

import numpy as np

from ..model.core import ModelError
from .paths import flatten
from .spec import build_scenario

FAILED = "error"  # termination of a run that could not be built, started or simulated
_STARTS: dict[tuple, np.ndarray] = {}  # balanced starts of this process, by what they depend on
_START_CACHE_SIZE = 4096


def _start(scenario) -> np.ndarray:
    """:func:`solve_start`, cached on the fields it reads (runs that only change gains share it)."""
    from ..simulate import solve_start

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
    """How a sweep simulates one run: the :class:`aerobalance.simulate.Runner`, with one log
    buffer reused across runs, the balanced starts cached, and inverse dynamics only when a
    wanted metric reads it. ``lap(stage)`` is called after each stage (build, start, compile,
    kernel, summary): the benchmark times them there."""

    def __init__(self, metrics, lap=None):
        from ..results import DYNAMICS_METRICS
        from ..simulate import Runner

        self.lap = lap or (lambda stage: None)
        self.runner = Runner(inverse_dynamics=any(m in DYNAMICS_METRICS for m in metrics), start=_start, lap=self.lap)

    def summary(self, base_dict: dict, values: dict) -> dict:
        """The flattened summary of the base scenario with ``values`` applied."""
        scenario = build_scenario(base_dict, values)
        self.lap("build")
        return flatten(self.runner.summary(scenario))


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
