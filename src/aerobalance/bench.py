"""Speed of the compiled loop (µs per simulated step), measured, never asserted in tests."""

from __future__ import annotations

import time

import numpy as np

from .simulate import Runner


def time_scenario(scenario, repeat: int = 5) -> dict:
    """First-call time (compile or cache load included) and the best warm µs per step of the
    runner's kernel stage."""
    runner = Runner()
    _, cs = runner.compile(scenario)
    t0 = time.perf_counter()
    data, cause, _, _ = runner.run(cs)
    first = time.perf_counter() - t0
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        runner.run(cs)
        best = min(best, time.perf_counter() - t0)
    steps = len(data)
    return {
        "steps": steps,
        "first_call_s": first,
        "us_per_step": best / max(steps, 1) * 1e6,
        "data": data,
        "compiled": cs,
    }


def base_and_joint_forces(scenario, data) -> np.ndarray:
    """The generalized forces of a run per step, our q order: U1 along body y, U2, joint torques."""
    from .kernel import COLUMNS, NCOL

    col = {c: i for i, c in enumerate(COLUMNS)}
    n = scenario.model.n_joints
    u1, u2, phi = data[:, col["U1"]], data[:, col["U2"]], data[:, col["roll"]]
    return np.column_stack([-u1 * np.sin(phi), u1 * np.cos(phi), u2, data[:, NCOL + 3 * n : NCOL + 4 * n]])


MUJOCO_STEPS = 1000


def mujoco_us_per_step(scenario, timed: dict, repeat: int = 5) -> dict:
    """MuJoCo's µs per step for the same model and forces (Euler and RK4), and each as a ratio to
    ours (``timed``: :func:`time_scenario`'s result). Open loop: MuJoCo gets our run's thrust, roll
    torque and joint torques per step over the first second (an open-loop replay drifts off and
    diverges later; the cost per step does not depend on the horizon)."""
    from .validation.rollout import rollout_seconds

    controls = base_and_joint_forces(scenario, timed["data"])[:MUJOCO_STEPS]
    cs = timed["compiled"]
    start = np.concatenate([cs.qb0, cs.qm0])
    out = {}
    for integrator in ("Euler", "RK4"):
        us = (
            rollout_seconds(scenario.model, start, controls, scenario.dt, integrator, repeat=repeat)
            / len(controls)
            * 1e6
        )
        out[f"mj_{integrator.lower()}"] = us
        out[f"{integrator.lower()}_ratio"] = us / timed["us_per_step"]
    return out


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


def time_robustness(configs, winds, seeds: int, workers: int, executor: str = "local") -> dict:
    """Wall seconds of a robustness study (:func:`aerobalance.robustness.run_study`, with model
    uncertainty) in a fresh folder, and, in the same call, of one plain sweep of as many 19 s
    ``sliding-battery`` runs (r_s swept, each solving its start), after both paths have compiled."""
    import shutil
    import tempfile
    from pathlib import Path

    from .robustness import Condition, run_study
    from .sweep.spec import spec_from_dict

    conditions = [Condition(w) for w in winds]
    out = Path(tempfile.mkdtemp(prefix="aerobalance-robustness-bench-"))
    try:
        run_study(configs[:1], conditions[:1], 1, out / "warm", uncertainty=True, workers=1, progress=False)
        wall = time.perf_counter()
        groups = run_study(
            configs,
            conditions,
            seeds,
            out / "study",
            uncertainty=True,
            executor=executor,
            workers=workers,
            progress=False,
        )
        study = time.perf_counter() - wall
    finally:
        shutil.rmtree(out)
    runs = sum(len(g.table["termination"]) for g in groups)
    plain = spec_from_dict(
        {
            "name": "plain",
            "base": "sliding-battery",
            "duration": 19,
            "parameters": [
                {"path": "model.bodies.battery.joint.origin[1]", "range": {"start": -0.06, "stop": 0.06, "num": runs}}
            ],
        }
    )
    sweep = time_sweep(plain, workers)
    return {
        "runs": runs,
        "wall_s": study,
        "runs_per_s": runs / study,
        "plain_wall_s": sweep["wall_s"],
        "ratio": study / sweep["wall_s"],
    }


def sweep_stages(spec, n: int = 40) -> dict:
    """CPU milliseconds per run of each stage of a sweep run (:class:`aerobalance.sweep.RunPath`,
    the balanced start solved afresh), in this process over the first ``n`` runs, and the
    kernel's µs per step."""
    from .sweep import RunPath, clear_start_cache

    clock: dict[str, float] = {}
    last = [time.process_time()]

    def lap(stage):
        now = time.process_time()
        clock[stage] = clock.get(stage, 0.0) + now - last[0]
        last[0] = now

    path = RunPath(spec.metrics, lap)

    runs = spec.runs()[:n]
    clear_start_cache()
    steps = 0
    for run in runs:
        last[0] = time.process_time()
        steps += path.summary(spec.base_dict, run.values)["steps"]
    out = {stage: 1e3 * seconds / len(runs) for stage, seconds in clock.items()}
    out["kernel_us_per_step"] = 1e6 * clock["kernel"] / steps
    return out
