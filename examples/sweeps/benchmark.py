"""Sweep benchmark (issue 9), not a test: 1,000 × 19 s sliding-battery runs, local executor.

    python examples/sweeps/benchmark.py [--workers 2] [--runs 1000]

Prints (1) the wall and CPU time of the whole sweep through ``run_sweep`` (process pool,
record, tables; no plots), after a warm-up sweep has compiled and cached the kernels; (2) where
one run's time goes in one process: building the scenario from its dict, the balanced start,
compiling to arrays, the kernel (µs per step) and the summary. The target is ≤ 8 s wall on 2 cores.
CPU time counts this process and its finished children (the pool's workers).
"""

from __future__ import annotations

import argparse
import resource
import shutil
import tempfile
import time
from pathlib import Path

from aerobalance import kernel as K
from aerobalance import sweep
from aerobalance.results import Result
from aerobalance.simulate import compile_scenario, solve_start

SPEC = Path(__file__).with_name("benchmark_1000.toml")


def cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def whole_sweep(spec, workers: int) -> tuple[float, float]:
    out = Path(tempfile.mkdtemp(prefix="sweep-bench-"))
    try:
        c, w = cpu(), time.perf_counter()
        sweep.run_sweep(spec, out, workers=workers, progress=False, plots=False)
        return time.perf_counter() - w, cpu() - c
    finally:
        shutil.rmtree(out)


def breakdown(spec, n: int = 40) -> dict[str, float]:
    """Milliseconds per run of each stage, in this process (one thread), over n runs."""
    import numba
    numba.set_num_threads(1)
    runs = spec.runs()[:n]
    t = dict.fromkeys(("build", "start", "compile", "kernel", "summary"), 0.0)
    steps = 0
    for run in runs:
        a = time.process_time()
        s = spec.scenario(run.values)
        b = time.process_time()
        q0 = solve_start(s)
        c = time.process_time()
        cs = compile_scenario(s, q0)
        d = time.process_time()
        ((data, cause, detail, cond),) = sweep.run_batch([cs])
        e = time.process_time()
        Result.from_log(s, q0, data, K.CAUSES[cause], detail, cond)
        f = time.process_time()
        for k, dt in zip(t, (b - a, c - b, d - c, e - d, f - e)):
            t[k] += dt
        steps += len(data)
    out = {k: 1e3 * v / n for k, v in t.items()}
    out["kernel_us_per_step"] = 1e6 * t["kernel"] / steps
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--runs", type=int, default=1000)
    args = p.parse_args()
    spec = sweep.load_spec(SPEC)
    if args.runs != len(spec.runs()):
        spec = sweep.SweepSpec(spec.name, spec.base, spec.base_dict,
                               (sweep.Parameter(spec.paths[0], spec.parameters[0].values[:args.runs]),),
                               metrics=spec.metrics)
    warm = sweep.SweepSpec(spec.name, spec.base, spec.base_dict,
                           (sweep.Parameter(spec.paths[0], spec.parameters[0].values[:4]),), metrics=spec.metrics)
    whole_sweep(warm, args.workers)  # compile (or load the cache) in every worker
    wall, used = whole_sweep(spec, args.workers)
    n = len(spec.runs())
    print(f"{n} runs × {spec.base.run_duration:g} s, {args.workers} workers: wall {wall:.2f} s "
          f"({1e3 * wall / n:.1f} ms/run), CPU {used:.2f} s ({1e3 * used / n:.1f} ms/run)")
    parts = breakdown(spec)
    print("one run, one thread (CPU ms): " + ", ".join(f"{k} {v:.2f}" for k, v in parts.items()
                                                   if k != "kernel_us_per_step")
          + f"; kernel {parts['kernel_us_per_step']:.2f} µs/step")
    python = sum(v for k, v in parts.items() if k not in ("kernel", "kernel_us_per_step"))
    print(f"Python per run {python:.2f} ms vs kernel {parts['kernel']:.2f} ms; on {args.workers} cores the "
          f"kernel alone needs ≥ {parts['kernel'] * n / args.workers / 1e3:.2f} s")


if __name__ == "__main__":
    main()
