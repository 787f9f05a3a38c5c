"""Load-picking figures (study §5): Fig. 5.1 forces, Fig. 5.2 path profile, Fig. 5.3 roll.

Each function takes finished :class:`~aerobalance.results.Result` objects (or a trajectory)
and returns a matplotlib figure; :func:`save_pick_figures` writes them as PNG.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 100
ROUND_OFF_RAD = 1e-12  # below this a roll is numerical noise (states ~0.1–1, ~2e4 steps of 1e-16)
GRASP_STYLE = dict(color="0.2", ls=":", lw=1.0)
LIFT_STYLE = dict(color="tab:green", ls="--", lw=1.0)


def _events(ax, result, label=True):
    """Vertical lines at the grasp and at the lift-off of ``result``."""
    grasp = result.scenario.payload.grasp_time
    ax.axvline(grasp, label=f"grasp {grasp:g} s" if label else None, **GRASP_STYLE)
    lift = result.summary.get("lift_off_time")
    if lift is not None:
        ax.axvline(lift, label=f"lift-off {lift:.3f} s" if label else None, **LIFT_STYLE)


def _ended(result) -> str:
    if result.termination == "completed":
        return ""
    detail = f" ({result.detail})" if result.detail else ""
    return f"ended: {result.termination}{detail} at {result.t[-1]:.2f} s"


def forces_figure(result):
    """Study Fig. 5.1: vertical force of the payload on the ground and on the end-effector (N)."""
    fig, ax = plt.subplots(figsize=(8.0, 4.5), constrained_layout=True)
    t = result.t
    ax.plot(t, result["contact_force"], color="tab:red", label="on the ground: contact spring force $F_{con}$")
    ax.plot(
        t, -result["payload_fy"], color="tab:blue", label="on the end-effector: $-F_y = m_l(g + \\ddot y_e) - F_{con}$"
    )
    _events(ax, result)
    m = result.scenario.payload.mass
    g = result.model.gravity
    ax.axhline(m * g, color="0.6", lw=0.8)
    ax.text(t[0], m * g, f" $m_l g$ = {m * g:.3f} N", va="bottom", fontsize="small", color="0.4")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("downward force of the payload (N)")
    ax.set_ylim(-0.05 * m * g, 1.15 * m * g)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="center left", fontsize="small")
    ax.set_title(
        f"Payload forces along y (study Fig. 5.1) — {result.scenario.name}, {m:g} kg, "
        f"$k_s$ = {result.scenario.payload.stiffness:g} N/m"
    )
    return fig


def trajectory_figure(trajectory, lift_off=None, dt=1e-3):
    """Study Fig. 5.2: desired end-effector velocity and acceleration, x and y (mm/s, mm/s²)."""
    t = np.arange(0.0, trajectory.duration + dt / 2, dt)
    _, vel, acc = trajectory.sample(t)
    fig, axes = plt.subplots(2, 2, figsize=(10.0, 6.0), sharex=True, constrained_layout=True)
    for col, axis in enumerate("xy"):
        for row, (values, what, unit) in enumerate(((vel, "velocity", "mm/s"), (acc, "acceleration", "mm/s²"))):
            ax = axes[row, col]
            ax.plot(t, 1e3 * values[:, col], color="tab:blue")
            ax.axvline(trajectory.grasp_time, **GRASP_STYLE)
            ax.axvline(trajectory.lift_time, **LIFT_STYLE)
            if lift_off is not None:
                ax.axvline(lift_off, color="tab:red", lw=0.8)
            ax.set_ylabel(f"{axis} {what} ({unit})")
            ax.grid(True, alpha=0.3)
        axes[1, col].set_xlabel("t (s)")
    fig.suptitle(
        "Desired end-effector velocity and acceleration (study Fig. 5.2)\ndotted: grasp; "
        "dashed: end of the slow retreat" + ("; red: lift-off in the run" if lift_off else "")
    )
    return fig


def roll_figure(results):
    """Study Fig. 5.3: the roll of each configuration (deg), lift-off marked, and log |roll|."""
    n = len(results)
    cols = 2
    rows = math.ceil(n / cols) + 1
    fig = plt.figure(figsize=(11.0, 2.4 * rows + 0.6), constrained_layout=True)
    grid = fig.add_gridspec(rows, cols)
    log_ax = fig.add_subplot(grid[rows - 1, :])
    for i, r in enumerate(results):
        ax = fig.add_subplot(grid[i // cols, i % cols])
        roll = np.degrees(r["roll"])
        ax.plot(r.t, roll, color=f"C{i}")
        _events(ax, r, label=i == 0)
        name = r.scenario.name.removeprefix("pick/")
        ended = _ended(r)
        ax.set_title(name + (f"\n{ended}" if ended else ""), fontsize="medium")
        ax.set_ylabel("roll (deg)")
        ax.set_xlim(0, r.scenario.run_duration)
        ax.grid(True, alpha=0.3)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
        if i == 0:
            ax.legend(fontsize="x-small", loc="lower left")
        # |roll| at exactly zero has no logarithm: those steps are left out of the log panel
        log_ax.semilogy(r.t, np.abs(roll), color=f"C{i}", lw=0.8, label=name)
    log_ax.axhline(
        math.degrees(ROUND_OFF_RAD), color="0.3", lw=0.8, ls="--", label=f"round-off ({ROUND_OFF_RAD:g} rad)"
    )
    log_ax.set_xlim(0, max(r.scenario.run_duration for r in results))
    log_ax.set_xlabel("t (s)")
    log_ax.set_ylabel("|roll| (deg)")
    log_ax.set_title("|roll|, log scale (the configurations differ by orders of magnitude)", fontsize="medium")
    log_ax.grid(True, which="major", alpha=0.3)
    log_ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.suptitle("UAV roll during load picking (study Fig. 5.3)")
    return fig


def save_pick_figures(results, out_dir, prefix="pick_"):
    """Write ``<prefix>forces.png`` (first completed run), ``<prefix>trajectory.png`` and
    ``<prefix>roll.png`` to ``out_dir``; returns the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    reference = next((r for r in results if r.termination == "completed"), results[0])
    figures = {
        "forces": forces_figure(reference),
        "trajectory": trajectory_figure(reference.scenario.trajectory, reference.summary.get("lift_off_time")),
        "roll": roll_figure(results),
    }
    paths = []
    for name, fig in figures.items():
        path = out / f"{prefix}{name}.png"
        fig.savefig(path, dpi=DPI)
        plt.close(fig)
        paths.append(path)
    return paths
