"""Figures of the MuJoCo validation (issue 8): ours against MuJoCo, and the Δt study.

Units: mm for the UAV translation, degrees for the roll; the differences in µm and µrad,
the scale at which they live.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from . import decorate, finish

# (key, index of its start value in q₀ (None: 0), label, unit, difference unit, scale to unit
# (None: degrees), scale to difference unit) of the three compared UAV coordinates
_QUANTITIES = (
    ("x", 0, "x − x₀", "mm", "µm", 1e3, 1e6),
    ("y", 1, "y − y₀", "mm", "µm", 1e3, 1e6),
    ("roll", None, "roll φ", "deg", "µrad", None, 1e6),
)


def overlay_figure(rep, q0, name: str):
    """Ours and MuJoCo's UAV x, y, roll (left) and MuJoCo − ours (right) on our time grid.

    Parameters
    ----------
    rep : Replay
    q0 : ndarray
        Our start (x₀, y₀ in m).
    name : str
        Scenario name for the title.
    """
    m = rep.metrics
    fig, axes = plt.subplots(3, 2, figsize=(12.0, 9.0), sharex=True, squeeze=False)
    heading = (
        f"MuJoCo replay — {name}, Δt = {1e3 * m['dt']:g} ms ours, MuJoCo {m['integrator']} "
        f"h = {1e3 * m['timestep']:g} ms; joint tracking error {m['joint_tracking_error']:.1e}"
    )
    if m.get("resolved_until") is not None:
        heading += (
            f"\ncompared up to t = {m['resolved_until']:.3f} s (then condition > 1e4 or joint acceleration > 1e3)"
        )
    elif rep.metrics["termination"] != "completed":
        heading += f"\nrun ended: {m['termination']} at t = {m['simulated_time']:.2f} s"
    fig.suptitle(heading)
    for row, (key, ref, label, unit, dunit, scale, dscale) in enumerate(_QUANTITIES):
        ours, theirs = rep.ours[key], getattr(rep, key)
        off = 0.0 if ref is None else q0[ref]
        if scale is None:  # roll in degrees
            show = np.degrees
        else:

            def show(v, off=off, scale=scale):
                return scale * (v - off)

        ax, dax = axes[row]
        ax.plot(rep.t, show(ours), label="ours", lw=2.0)
        ax.plot(rep.t, show(theirs), label="MuJoCo", lw=1.0, ls="--")
        last = row == len(_QUANTITIES) - 1
        decorate(ax, f"{label} ({unit})", "t (s)" if last else None, legend=True)
        dax.plot(rep.t, dscale * (theirs - ours), color="C3", lw=1.0)
        si = "rad" if key == "roll" else "m"
        dax.set_title(
            f"max |Δ| = {m[f'max_abs_d{key}']:.2e} {si} = {100 * m[f'd{key}_share']:.3g} % "
            f"of our peak; allowed {m[f'd{key}_allowed']:.1e} {si}",
            fontsize="small",
        )
        decorate(dax, f"MuJoCo − ours, {label} ({dunit})", "t (s)" if last else None)
    return finish(fig)


def dt_study_figure(rows):
    """max |Δroll|, |Δx|, |Δy| against our Δt (log-log), one line per scenario, slope-1 guide.

    Parameters
    ----------
    rows : list of dict
        Rows of the Δt study: ``preset``, ``dt`` (s) and the replay metrics.
    """
    fig, axes = plt.subplots(1, 3, figsize=(16.0, 6.0), squeeze=False)
    fig.suptitle("MuJoCo replay against our Δt: the difference shrinks as O(Δt) (dotted: slope 1)")
    names = list(dict.fromkeys(r["preset"] for r in rows))
    colours = plt.get_cmap("tab20")
    ticks = sorted({1e3 * r["dt"] for r in rows})
    for ax, (key, unit) in zip(axes[0], (("roll", "rad"), ("x", "m"), ("y", "m"))):
        for i, name in enumerate(names):
            pts = sorted((r["dt"], r[f"max_abs_d{key}"]) for r in rows if r["preset"] == name)
            ax.loglog(
                [1e3 * p[0] for p in pts],
                [p[1] for p in pts],
                marker="os^D"[i // 10 % 4],
                color=colours(i % 20),
                ls="-" if i % 2 == 0 else "--",
                lw=1.2,
                label=name,
            )
        span = np.array([ticks[0], ticks[-1]])
        top = max(r[f"max_abs_d{key}"] for r in rows)
        ax.loglog(span, 2.0 * top * span / span[-1], color="k", ls=":", lw=1.5)
        ax.set_xticks(ticks, [f"{v:g}" for v in ticks])
        ax.minorticks_off()
        decorate(ax, f"max |MuJoCo − ours|, {key} ({unit})", "our Δt (ms)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="center right", fontsize="small")
    fig.tight_layout(rect=(0.0, 0.0, 0.83, 1.0))
    return fig
