"""``aerobalance bench``: µs per simulated step per preset, with MuJoCo's rollout of the same model."""

from __future__ import annotations


MUJOCO_STEPS = 1000


def add(sub):
    p = sub.add_parser("bench", help="µs per simulated step, ours and MuJoCo's (Euler, RK4), as ratios")
    p.add_argument("presets", nargs="*", help="presets (default: all)")
    p.add_argument("--duration", type=float, default=19.0, help="figure-eight period, s")
    p.add_argument("--repeat", type=int, default=5, help="timed repetitions (the best counts)")
    p.add_argument("--no-mujoco", action="store_true", help="skip the MuJoCo rollouts")
    p.add_argument("--sweep", metavar="SPEC", help="instead: time a whole sweep (e.g. "
                   "examples/sweeps/benchmark_1000.toml) and split one run into its stages")
    p.add_argument("--workers", type=int, help="sweep processes (default: all cores)")
    p.set_defaults(func=bench)


def bench_sweep(args) -> int:
    from ..bench import sweep_stages, time_sweep
    from ..sweep import default_workers, load_spec
    spec = load_spec(args.sweep)
    workers = args.workers or default_workers()
    t = time_sweep(spec, workers)
    print(f"{spec.name}: {t['runs']} runs × {spec.base.run_duration:g} s on {workers} workers: wall "
          f"{t['wall_s']:.2f} s ({1e3 * t['wall_s'] / t['runs']:.2f} ms/run), CPU {t['cpu_s']:.2f} s")
    parts = sweep_stages(spec)
    python = sum(v for k, v in parts.items() if k not in ("kernel", "kernel_us_per_step"))
    print("one run, one process (CPU ms): " + ", ".join(f"{k} {v:.2f}" for k, v in parts.items()
                                                    if k != "kernel_us_per_step")
          + f" (kernel {parts['kernel_us_per_step']:.3f} µs/step; Python {python:.2f} ms)")
    return 0


def bench(args) -> int:
    if args.sweep:
        return bench_sweep(args)
    import time

    import numpy as np

    from ..bench import base_and_joint_forces, time_scenario
    from ..presets import preset, preset_names
    names = args.presets or preset_names()
    if args.repeat < 1:
        raise ValueError(f"--repeat: must be >= 1, got {args.repeat}")
    t0 = time.perf_counter()
    time_scenario(preset(names[0], duration=args.duration), repeat=1)
    print(f"compile (or cache load) of the loop, first preset: {time.perf_counter() - t0:.2f} s")
    header = f"{'preset':30s} {'steps':>6s} {'first s':>8s} {'us/step':>8s}"
    if not args.no_mujoco:
        from ..validation.rollout import rollout_seconds
        header += f" {'MJ Euler':>9s} {'MJ RK4':>8s} {'Euler/ours':>10s} {'RK4/ours':>9s}"
    print(header)
    # ours for every preset first: MuJoCo's rollout leaves threads that would slow what follows
    timed = [(name, preset(name, duration=args.duration)) for name in names]
    timed = [(name, scenario, time_scenario(scenario, repeat=args.repeat)) for name, scenario in timed]
    for name, scenario, t in timed:
        line = f"{name:30s} {t['steps']:6d} {t['first_call_s']:8.3f} {t['us_per_step']:8.3f}"
        if not args.no_mujoco:
            # open loop: MuJoCo gets our run's thrust, roll torque and joint torques per step, over
            # the first second (an open-loop replay drifts off and diverges later; the cost per
            # step does not depend on the horizon)
            controls = base_and_joint_forces(scenario, t["data"])[:MUJOCO_STEPS]
            cs = t["compiled"]
            start = np.concatenate([cs.qb0, cs.qm0])
            mj = {i: rollout_seconds(scenario.model, start, controls, scenario.dt, i, repeat=args.repeat)
                  / len(controls) * 1e6 for i in ("Euler", "RK4")}
            line += (f" {mj['Euler']:9.3f} {mj['RK4']:8.3f} {mj['Euler'] / t['us_per_step']:10.1f}"
                     f" {mj['RK4'] / t['us_per_step']:9.1f}")
        print(line, flush=True)
    return 0
