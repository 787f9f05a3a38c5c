"""What makes the redundant 3R presets feasible (docs/design.md: 3R feasibility, issue 5): a small systematic study.

With the zero-reaction-torque row (study §3.2, §4.1–4.2) the 3R arm's self-motion is not fixed by the
end-effector rows; the row decides it, and it can drive the arm into a configuration where the task
matrix is singular. This script varies one knob at a time about the presets and records, for both
figure-eights (19 s and 10 s), whether the run completes, when it stops (and why) and its peak joint
speed:

1. the free parameter of the redundant start (``Start.fixed`` joint q1 and the elbow branch of the
   remaining joints; for the square initial-3r start with the gravity term, its two branches);
2. the row variant ``ZeroReactionTorque(gravity=False)`` (the UAV carries the arm's gravity moment);
3. the trajectory size (FigureEight ax, ay scaled together);
4. the damping λ of damped least squares;
5. the gain k₀ of the null-space CoG objective (EE rows only, thesis ref. [26]).

It also draws where the quasi-static zero-shoulder-torque configuration exists at all (the arm CoG
under the UAV CoG with the end-effector at a given point) against the figure-eight.

Run: ``.venv/bin/python examples/redundant_study.py [--out docs/figures]``; writes
``redundant_*.png`` and ``redundant_study.json`` and prints the tables of docs/redundant.md.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import aerobalance as ab  # noqa: E402
from aerobalance.balancing import ZeroReactionTorque  # noqa: E402
from aerobalance.model.core import ModelError  # noqa: E402
from aerobalance.scenario import Solver, Start  # noqa: E402
from aerobalance.simulate import compile_scenario, run_compiled  # noqa: E402
from aerobalance.trajectories import FigureEight  # noqa: E402

DURATIONS = (19.0, 10.0)
STUDY_SPEED = 3.0  # rad/s, the peak the study reports for its 3R runs (§4.1, §4.2)
DLS_LAMBDA, NS_GAIN = 2e-3, 300.0  # the values chosen for initial-3r-dls and initial-3r-nullspace


def arm_geometry(model):
    """Link lengths l_k (m) and CoG weights w_k of the serial 3R arm (x_G = Σ w_k l_k cos θ_k)."""
    links = [model.body(f"link{i}") for i in (1, 2, 3)]
    lengths = [model.body("link2").joint.origin[0], model.body("link3").joint.origin[0], model.point("ee").position[0]]
    masses = np.array([b.mass for b in links])
    # link k contributes its own CoG (com along the link) and carries every later link at its tip
    w = [(links[k].mass * links[k].com[0] / lengths[k] + masses[k + 1 :].sum()) / masses.sum() for k in range(3)]
    return np.array(lengths), np.array(w)


def branch_guess(model, q1, sign, ee=(0.15, -0.30)):
    """Joints q2, q3 (rad) that put the end-effector at ``ee`` with q1 fixed; elbow q3 sign ``sign``."""
    lengths, _ = arm_geometry(model)
    a = q1 - math.pi / 2  # joint 1 hangs down at q1 = 0 (docs/assumptions.md)
    d = np.asarray(ee) - lengths[0] * np.array([math.cos(a), math.sin(a)])
    c3 = (d @ d - lengths[1] ** 2 - lengths[2] ** 2) / (2 * lengths[1] * lengths[2])
    if abs(c3) > 1:
        return None
    q3 = sign * math.acos(c3)
    q2 = math.atan2(d[1], d[0]) - math.atan2(lengths[2] * math.sin(q3), lengths[1] + lengths[2] * math.cos(q3)) - a
    return (q2 + math.pi) % (2 * math.pi) - math.pi, q3


def start_fixed_q1(scenario, q1, sign):
    """The redundant start with joint q1 pinned, on elbow branch ``sign`` (None if unreachable)."""
    g = branch_guess(scenario.model, q1, sign)
    if g is None:
        return None
    guess = (("q2", g[0]), ("q3", g[1])) + tuple((j, 0.0) for j in scenario.model.joint_names if j == "qc")
    return Start(guess=guess, fixed=(("q1", round(float(q1), 4)),))


def measure(scenario) -> dict:
    """Run one scenario: completed?, stop time (s) and cause, peak joint speed (rad/s), roll, dx."""
    try:
        r = ab.simulate(scenario)
    except ModelError as exc:
        return {"termination": "no-start", "error": str(exc)}
    s = r.summary
    speeds = {j: v for j, v in s["max_joint_speed"].items() if j != "qc"}
    return {
        "termination": s["termination"],
        "time": s["simulated_time"],
        "completed": s["termination"] == "completed",
        "max_speed": max(speeds.values()),
        "max_speed_joint": max(speeds, key=speeds.get),
        "max_roll_deg": s["max_abs_roll_deg"],
        "max_dx": s["max_abs_dx"],
        "ee_max_error": s["ee_max_error"],
        "condition_at_stop": s["condition_at_stop"],
    }


def both(name, **changes) -> list[dict]:
    return [measure(ab.preset(name, duration=d, **changes)) for d in DURATIONS]


def zrt(name, gravity):
    return (ZeroReactionTorque(gravity=gravity),) + tuple(
        law for law in ab.preset(name).laws if law.kind != "zero-reaction-torque"
    )


# --- the knobs ------------------------------------------------------------------------------------
# the cases varied: (preset, gravity term of the zero-torque row, start); the start is the study's
# default guess (GUESS) or q1 pinned on the q3 > 0 branch at the value this study chose (docs/redundant.md)
GUESS = "guess (0.3, 0.8, 0.5)"
CASES = (("initial-3r", True, GUESS), ("initial-3r", False, 0.75), ("sliding-battery-3r", True, 0.85))


def case_changes(name, gravity, start):
    laws = (ZeroReactionTorque(gravity=gravity),) + tuple(
        x for x in ab.preset(name).laws if x.kind != "zero-reaction-torque"
    )
    st = (
        Start(guess=(("q1", 0.3), ("q2", 0.8), ("q3", 0.5)))
        if start == GUESS
        else start_fixed_q1(ab.preset(name), start, 1)
    )
    return {"laws": laws, "start": st}


def label(name, gravity, start):
    return f"{name}, gravity {'on' if gravity else 'off'}, start {start if start == GUESS else f'q1 = {start}'}"


def sweep_start(q1_grid):
    out = {}
    for name, gravity, _ in CASES[1:]:  # the square start of CASES[0] has no free joint: square_branches
        base = ab.preset(name)
        rows = []
        for sign in (1, -1):
            for q1 in q1_grid:
                start = start_fixed_q1(base, q1, sign)
                if start is None:
                    continue
                laws = case_changes(name, gravity, GUESS)["laws"]
                rows.append({"q1": float(q1), "branch": sign, "runs": both(name, laws=laws, start=start)})
        out[f"{name}, gravity {'on' if gravity else 'off'}"] = rows
    return out


def square_branches(name="initial-3r"):
    """The distinct solutions of the square initial-3r start (EE + arm CoG under the UAV CoG)."""
    from aerobalance.simulate import solve_start

    laws = case_changes(name, True, GUESS)["laws"]
    found = []
    for g in np.stack(np.meshgrid(*[np.linspace(-1.5, 1.5, 5)] * 3), -1).reshape(-1, 3):
        try:
            q = solve_start(
                ab.preset(name, laws=laws, start=Start(guess=tuple(zip(("q1", "q2", "q3"), map(float, g)))))
            )
        except ModelError:
            continue
        qm = (q[3:] + math.pi) % (2 * math.pi) - math.pi
        if not any(np.allclose(qm, f, atol=1e-6) for f in found):
            found.append(qm)
    return [
        {
            "q": [float(v) for v in qm],
            "runs": both(name, laws=laws, start=Start(guess=tuple(zip(("q1", "q2", "q3"), map(float, qm))))),
        }
        for qm in found
    ]


def sweep(values, changes):
    """One knob over ``values`` for every case; ``changes(value)`` gives the scenario fields per period."""
    return {
        label(*case): [
            {
                "value": float(v),
                "runs": [
                    measure(ab.preset(case[0], duration=d, **case_changes(*case), **changes(v, d))) for d in DURATIONS
                ],
            }
            for v in values
        ]
        for case in CASES
    }


def sweep_size(scales):
    return sweep(scales, lambda s, d: {"trajectory": FigureEight(d, 0.10 * s, 0.05 * s)})


def sweep_damping(lams):
    return sweep(lams, lambda lam, d: {"solver": Solver("damped-least-squares", damping=float(lam))})


def sweep_nullspace(gains):
    return [
        {
            "value": float(k),
            "runs": both("initial-3r-nullspace", solver=Solver("weighted-min-norm", nullspace_gain=float(k))),
        }
        for k in gains
    ]


def gravity_stop_points(scales=(1.0, 0.5, 0.25)):
    """Where the full-row (gravity on) initial-3r runs stop: (branch q1, T, scale, end, t, EE x, EE y)."""
    rows = []
    for b in square_branches():
        start = Start(guess=tuple(zip(("q1", "q2", "q3"), b["q"])))
        for d in DURATIONS:
            for sc in scales:
                r = ab.simulate(
                    ab.preset(
                        "initial-3r",
                        duration=d,
                        laws=case_changes("initial-3r", True, GUESS)["laws"],
                        start=start,
                        trajectory=FigureEight(d, 0.10 * sc, 0.05 * sc),
                    )
                )
                rows.append(
                    (
                        b["q"][0],
                        d,
                        sc,
                        r.termination,
                        float(r.t[-1]),
                        float(r["ee_x_des"][-1]),
                        float(r["ee_y_des"][-1]),
                    )
                )
    return rows


def us_per_step(names, repeats=5) -> dict:
    """Wall time of the compiled loop per step (µs), best of ``repeats``, 19 s runs."""
    out = {}
    for name in names:
        cs = compile_scenario(ab.preset(name, duration=19))
        steps = len(run_compiled(cs)[0])  # a run that stops early is timed over its own steps
        best = min(_timed(run_compiled, cs) for _ in range(repeats))
        out[name] = best / steps * 1e6
    return out


def _timed(fn, arg):
    t0 = time.perf_counter()
    fn(arg)
    return time.perf_counter() - t0


# --- quasi-static feasibility of the gravity row ----------------------------------------------------
def zero_torque_region(model, n=500):
    """End-effector points (m, from the UAV CoG) where a 3R configuration has its CoG under r_B."""
    lengths, w = arm_geometry(model)
    t2, t3 = np.meshgrid(np.linspace(-math.pi, math.pi, n), np.linspace(-math.pi, math.pi, n))
    c1 = -(w[1] * lengths[1] * np.cos(t2) + w[2] * lengths[2] * np.cos(t3)) / (w[0] * lengths[0])
    ok = np.abs(c1) <= 1
    pts = []
    for s in (1, -1):
        t1 = np.arctan2(s * np.sqrt(1 - c1[ok] ** 2), c1[ok])
        pts.append(
            np.column_stack(
                [
                    lengths[0] * np.cos(t1) + lengths[1] * np.cos(t2[ok]) + lengths[2] * np.cos(t3[ok]),
                    lengths[0] * np.sin(t1) + lengths[1] * np.sin(t2[ok]) + lengths[2] * np.sin(t3[ok]),
                ]
            )
        )
    return np.vstack(pts)


# --- figures ------------------------------------------------------------------------------------
def _speed_axis(ax):
    ax.set_yscale("log")
    ax.axhline(STUDY_SPEED, color="0.4", ls=":", lw=1)
    ax.text(ax.get_xlim()[0], STUDY_SPEED * 1.15, " study ≈ 3 rad/s", fontsize=7, color="0.3")
    ax.set_ylabel("peak joint speed, rad/s")


def _plot_runs(ax_t, ax_v, x, runs, label, color, marker="o"):
    for k, (d, ls) in enumerate(zip(DURATIONS, ("-", "--"))):
        t = [r[k].get("time", 0.0) / d for r in runs]
        v = [max(r[k].get("max_speed", np.nan), 1e-3) for r in runs]
        done = np.array([r[k].get("completed", False) for r in runs])
        ax_t.plot(x, t, ls, color=color, lw=1, label=f"{label}, {d:.0f} s")
        ax_v.plot(x, v, ls, color=color, lw=1, label=f"{label}, {d:.0f} s")
        xv = np.asarray(x)
        ax_v.plot(xv[done], np.asarray(v)[done], marker, color=color, ms=4, ls="none")


def figure_start(res, path):
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for j, (case, rows) in enumerate(res.items()):
        for sign, color in ((1, "tab:blue"), (-1, "tab:red")):
            sel = [r for r in rows if r["branch"] == sign]
            _plot_runs(
                axes[0, j],
                axes[1, j],
                [r["q1"] for r in sel],
                [r["runs"] for r in sel],
                f"q3 {'>' if sign > 0 else '<'} 0",
                color,
            )
        chosen = CASES[j + 1][2]
        for ax in axes[:, j]:
            ax.axvline(chosen, color="0.3", lw=0.8, ls="-.")
        axes[0, j].text(chosen, 1.03, f" preset q1 = {chosen}", fontsize=8, transform=axes[0, j].get_xaxis_transform())
        axes[0, j].set_title(case + "\n", fontsize=10)
        axes[1, j].set_xlabel("start joint q1 (fixed), rad")
        _speed_axis(axes[1, j])
    axes[0, 0].set_ylabel("survived fraction of the run")
    axes[0, 0].legend(fontsize=7, loc="lower left")
    fig.suptitle(
        "Redundant start: survival and peak joint speed vs the free start joint q1 "
        "(dots: completed runs; solid 19 s, dashed 10 s)",
        fontsize=11,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure_knob(res, path, xlabel, title, logx=False, mark=None):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.3))
    for (case, rows), color in zip(res.items(), ("tab:blue", "tab:orange", "tab:green")):
        _plot_runs(axes[0], axes[1], [r["value"] for r in rows], [r["runs"] for r in rows], case, color)
    axes[0].set_ylabel("survived fraction of the run")
    _speed_axis(axes[1])
    for ax in axes:
        ax.set_xlabel(xlabel)
        if logx:
            ax.set_xscale("log")
        if mark is not None:
            ax.axvline(mark[0], color="0.3", lw=0.8, ls="-.")
            ax.text(mark[0], 1.01, " " + mark[1], fontsize=8, transform=ax.get_xaxis_transform())
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(title + " (dots: completed runs; solid 19 s, dashed 10 s)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure_damping_roll(res, path):
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for (case, rows), color in zip(res.items(), ("tab:blue", "tab:orange", "tab:green")):
        for k, (d, ls) in enumerate(zip(DURATIONS, ("-", "--"))):
            pts = [(r["value"], r["runs"][k]["max_roll_deg"]) for r in rows if r["runs"][k].get("completed")]
            if pts:
                ax.plot(*zip(*pts), ls, marker="o", ms=3, color=color, label=f"{case}, {d:.0f} s")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("DLS damping λ")
    ax.set_ylabel("max |roll| of completed runs, deg")
    ax.set_title("DLS trades the zero-torque row (roll) for joint speed", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure_nullspace(res, path):
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    k = [r["value"] for r in res]
    for j, (d, ls) in enumerate(zip(DURATIONS, ("-", "--"))):
        axes[0].plot(k, [r["runs"][j]["max_dx"] * 1e3 for r in res], ls, marker="o", ms=3, label=f"{d:.0f} s")
        axes[1].plot(k, [r["runs"][j]["max_roll_deg"] for r in res], ls, marker="o", ms=3, label=f"{d:.0f} s")
        axes[2].plot(k, [r["runs"][j]["max_speed"] for r in res], ls, marker="o", ms=3, label=f"{d:.0f} s")
    for ax, lab in zip(axes, ("max |Δx| of the UAV, mm", "max |roll|, deg", "peak joint speed, rad/s")):
        ax.set_xscale("symlog", linthresh=1.0)
        ax.axvline(NS_GAIN, color="0.3", lw=0.8, ls="-.")
        ax.set_xlabel("null-space gain k₀")
        ax.set_ylabel(lab)
        ax.legend(fontsize=8)
    fig.suptitle("initial-3r-nullspace: EE rows + CoG objective in the null space, vs its gain", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure_region(model, size_res, path):
    pts = zero_torque_region(model)
    fig, ax = plt.subplots(figsize=(6.5, 4.6))
    ax.plot(pts[:, 0], pts[:, 1], ",", color="0.75")
    th = np.linspace(0, 2 * math.pi, 400)
    for s, color in ((1.0, "tab:red"), (0.5, "tab:orange"), (0.25, "tab:green")):
        ax.plot(
            0.15 + 0.10 * s * np.sin(th), -0.30 + 0.05 * s * np.sin(2 * th), color=color, label=f"figure-eight × {s}"
        )
    near = pts[np.abs(pts[:, 1] + 0.30) < 0.05]
    xmax = near[:, 0].max()
    ax.axvline(xmax, color="k", ls=":", lw=1)
    ax.text(xmax + 0.01, -0.12, f"EE x ≤ {xmax * 1e3:.0f} mm\nfor y in [−350, −250] mm", fontsize=8)
    ax.plot(0, 0, "k+", ms=10)
    ax.text(0.01, 0.01, "UAV CoG = joint 1", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlim(-0.5, 0.5)
    ax.set_ylim(-0.52, 0.12)
    ax.set_xlabel("end-effector x from the UAV CoG, m")
    ax.set_ylabel("end-effector y, m")
    ax.set_title(
        "Grey: EE points where the 3R arm can hang with its CoG\nunder the UAV CoG (zero shoulder torque at rest)",
        fontsize=10,
    )
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return float(xmax)


# --- tables -------------------------------------------------------------------------------------
def _cell(r):
    if r.get("termination") == "no-start":
        return "no start"
    stop = "ok" if r["completed"] else f"{r['termination']} {r['time']:.2f} s"
    return f"{stop}, {r['max_speed']:.3g}"


def print_table(title, rows, key):
    print(f"\n{title}\n\n| {key} | 19 s: end, peak rad/s | 10 s: end, peak rad/s |\n|---|---|---|")
    for r in rows:
        value = r[key] if not isinstance(r[key], float) else f"{r[key]:.4g}"
        print(f"| {value} | {_cell(r['runs'][0])} | {_cell(r['runs'][1])} |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="docs/figures", help="folder for the PNGs and the JSON")
    a = p.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    res = {
        "square_branches": square_branches(),
        "start": sweep_start(np.round(np.arange(-0.6, 1.51, 0.05), 3)),
        "size": sweep_size([0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.75, 1.0]),
        "damping": sweep_damping(np.logspace(-4, -1.5, 11)),
        "nullspace": sweep_nullspace([0, 1, 3, 10, 30, 100, 300, 1000, 3000, 10000]),
        "gravity_stop_points": gravity_stop_points(),
        "us_per_step": us_per_step(
            [n for n in ab.preset_names() if "3r" in n and "/" not in n] + ["initial-2r", "arm-on-slider"]
        ),
    }
    res["zero_torque_xmax"] = figure_region(
        ab.preset("initial-3r").model, res["size"], out / "redundant_zrt_region.png"
    )
    figure_start(res["start"], out / "redundant_start.png")
    figure_knob(
        res["size"], out / "redundant_size.png", "figure-eight scale (× ax = 0.10 m, ay = 0.05 m)", "Trajectory size"
    )
    figure_knob(
        res["damping"],
        out / "redundant_dls.png",
        "DLS damping λ",
        "Damped least squares",
        logx=True,
        mark=(DLS_LAMBDA, f"initial-3r-dls λ = {DLS_LAMBDA:g}"),
    )
    figure_damping_roll(res["damping"], out / "redundant_dls_roll.png")
    figure_nullspace(res["nullspace"], out / "redundant_nullspace.png")
    (out / "redundant_study.json").write_text(json.dumps(res, indent=1, default=float) + "\n")
    for b in res["square_branches"]:
        print("square start branch", np.round(b["q"], 4), [_cell(r) for r in b["runs"]])
    for case, rows in res["start"].items():
        print_table(f"start, {case}", rows, "q1")
    for knob in ("size", "damping"):
        for case, rows in res[knob].items():
            print_table(f"{knob}, {case}", rows, "value")
    print_table("null-space gain", res["nullspace"], "value")
    print("\n| start q1 | T (s) | scale | end | t (s) | EE x, mm | EE y, mm |\n|---|---|---|---|---|---|---|")
    for q1, d, sc, end, t, x, y in res["gravity_stop_points"]:
        print(f"| {q1:.3f} | {d:.0f} | {sc} | {end} | {t:.2f} | {x * 1e3:.1f} | {y * 1e3:.1f} |")
    print("\nµs/step:", {k: round(v, 2) for k, v in res["us_per_step"].items()})
    print(f"zero-shoulder-torque EE x limit: {res['zero_torque_xmax'] * 1e3:.1f} mm")


if __name__ == "__main__":
    main()
