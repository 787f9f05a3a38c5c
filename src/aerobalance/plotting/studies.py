"""Figures of the parameter studies (:mod:`aerobalance.studies`)."""

from __future__ import annotations

from . import decorate, finish, panels, save


def rs_figure(rows, path=None):
    """Max |roll| (deg) and max |Δx| (mm) against r_s (study §2.2, R4), one panel each."""
    rs = [r["r_s_m"] for r in rows]
    durations = sorted({r["duration_s"] for r in rows})
    fig, (a_roll, a_dx) = panels(
        2,
        "Static sliding battery: peak roll and drift against the rail height r_s\n"
        f"({' / '.join(f'{d:g}' for d in durations)} s figure-eight; "
        "r_s < 0: below the UAV CoG)",
    )
    a_roll.plot(rs, [r["max_roll_deg"] for r in rows], marker="o")
    a_dx.plot(rs, [r["max_dx_mm"] for r in rows], marker="o", color="C1")
    for ax in (a_roll, a_dx):
        ax.axvline(-0.03, color="0.5", ls=":", lw=1)
    a_roll.annotate(
        "study's choice −0.03 m",
        xy=(-0.03, 0.95),
        xycoords=("data", "axes fraction"),
        ha="right",
        va="top",
        fontsize="small",
        color="0.4",
    )
    decorate(a_roll, "max |roll φ| (deg)", None)
    decorate(a_dx, "max |x − x₀| (mm)", "r_s (m)")
    fig = finish(fig)
    return save(fig, path) if path is not None else fig
