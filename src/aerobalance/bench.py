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
