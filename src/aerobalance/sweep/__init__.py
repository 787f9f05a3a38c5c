"""Design sweeps: any scenario field over values, ranges or random samples, run in batches (docs/design.md).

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

The modules: :mod:`~aerobalance.sweep.spec` (the TOML form and its validation, the shipped specs),
:mod:`~aerobalance.sweep.paths` (the path language), :mod:`~aerobalance.sweep.runs` (one run and a
chunk of runs), :mod:`~aerobalance.sweep.executors` (local pool, Ray), :mod:`~aerobalance.sweep.record`
(the resumable JSON-lines record), :mod:`~aerobalance.sweep.outputs` (the tables) and
:mod:`~aerobalance.sweep.run` (:func:`run_sweep`); the figures are :mod:`aerobalance.plotting.sweep`.
"""

from .executors import default_workers
from .outputs import TABLE, results_table, write_table
from .paths import flatten, parse_path
from .record import RECORD, Record
from .run import SweepOutcome, run_sweep
from .runs import FAILED, RunPath, clear_start_cache, run_chunk
from .spec import (
    DEFAULT_METRICS,
    MODES,
    SPECS,
    Parameter,
    Run,
    SweepSpec,
    build_scenario,
    load_spec,
    run_id,
    shipped_spec,
    shipped_specs,
    spec_from_dict,
    summary_keys,
)

__all__ = [
    "DEFAULT_METRICS",
    "FAILED",
    "MODES",
    "RECORD",
    "SPECS",
    "TABLE",
    "Parameter",
    "Record",
    "Run",
    "RunPath",
    "SweepOutcome",
    "SweepSpec",
    "build_scenario",
    "clear_start_cache",
    "default_workers",
    "flatten",
    "load_spec",
    "parse_path",
    "results_table",
    "run_chunk",
    "run_id",
    "run_sweep",
    "shipped_spec",
    "shipped_specs",
    "spec_from_dict",
    "summary_keys",
    "write_table",
]
