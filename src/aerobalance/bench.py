"""Speed of the compiled loop (µs per simulated step), measured, never asserted in tests."""

from __future__ import annotations

import time

import numpy as np

from .simulate import compile_scenario, run_compiled


def time_scenario(scenario, repeat: int = 5) -> dict:
    """First-call time (compile or cache load included) and the best warm µs per step."""
    cs = compile_scenario(scenario)
    t0 = time.perf_counter()
    data, cause, _, _ = run_compiled(cs)
    first = time.perf_counter() - t0
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        run_compiled(cs)
        best = min(best, time.perf_counter() - t0)
    steps = len(data)
    return {"steps": steps, "first_call_s": first, "us_per_step": best / max(steps, 1) * 1e6,
            "data": data, "compiled": cs}


def base_and_joint_forces(scenario, data) -> np.ndarray:
    """The generalized forces of a run per step, our q order: U1 along body y, U2, joint torques."""
    from .kernel import COLUMNS, NCOL
    col = {c: i for i, c in enumerate(COLUMNS)}
    n = scenario.model.n_joints
    u1, u2, phi = data[:, col["U1"]], data[:, col["U2"]], data[:, col["roll"]]
    return np.column_stack([-u1 * np.sin(phi), u1 * np.cos(phi), u2, data[:, NCOL + 3 * n:NCOL + 4 * n]])


def _cpu_seconds() -> float:
    """CPU time of this process and of its finished children (a sweep pool's workers)."""
    import resource
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def time_sweep(spec, workers: int) -> dict:
    """Wall and CPU seconds of a whole sweep (pool, record, tables; no plots) in a fresh folder,
    after one run in this process has compiled the kernels (or loaded them from numba's cache)."""
    import shutil
    import tempfile
    from pathlib import Path

    from .sweep import run_chunk, run_sweep
    first = spec.runs()[0]
    run_chunk(spec.base_dict, [(first.index, first.run_id, first.values)], spec.metrics)
    out = Path(tempfile.mkdtemp(prefix="aerobalance-sweep-bench-"))
    try:
        cpu, wall = _cpu_seconds(), time.perf_counter()
        done = run_sweep(spec, out, workers=workers, progress=False, plots=False)
        return {"runs": done.computed, "wall_s": time.perf_counter() - wall, "cpu_s": _cpu_seconds() - cpu}
    finally:
        shutil.rmtree(out)


def sweep_stages(spec, n: int = 40) -> dict:
    """CPU milliseconds per run of each stage of a sweep run (as :func:`aerobalance.sweep.run_chunk`
    does them), in this process over the first ``n`` runs, and the kernel's µs per step."""
    from . import kernel as K
    from .results import DYNAMICS_METRICS, Result
    from .simulate import log_shape, solve_start
    dynamics = any(m in DYNAMICS_METRICS for m in spec.metrics)
    clock = dict.fromkeys(("build", "start", "compile", "kernel", "summary"), 0.0)
    steps = 0
    for run in spec.runs()[:n]:
        t = [time.process_time()]
        scenario = spec.scenario(run.values)
        t.append(time.process_time())
        q0 = solve_start(scenario)
        t.append(time.process_time())
        cs = compile_scenario(scenario, q0, inverse_dynamics=dynamics)
        buffer = np.empty(int(np.prod(log_shape(cs))))
        t.append(time.process_time())
        data, cause, detail, cond = run_compiled(cs, buffer)
        t.append(time.process_time())
        Result.from_log(scenario, q0, data, K.CAUSES[cause], detail, cond, dynamics)
        t.append(time.process_time())
        for stage, a, b in zip(clock, t, t[1:]):
            clock[stage] += b - a
        steps += len(data)
    runs = min(n, len(spec.runs()))
    out = {stage: 1e3 * seconds / runs for stage, seconds in clock.items()}
    out["kernel_us_per_step"] = 1e6 * clock["kernel"] / steps
    return out
