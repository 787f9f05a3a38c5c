"""Parameter studies of the reference study (no matplotlib here).

:func:`rs_study` is the study's r_s study (§2.2, claim R4): the static sliding battery with its
rail at body height r_s ∈ {+0.06 … −0.06} m; the study finds the roll falls monotonically as
r_s decreases (a battery below the UAV CoG helps) and keeps −0.03 m as a compromise with
ground clearance.
"""

from __future__ import annotations

import dataclasses

from .compare import metrics, ratio
from .presets import preset
from .simulate import simulate

RS_VALUES = (0.06, 0.03, 0.01, 0.0, -0.01, -0.03, -0.06)  # m, study §2.2

# (key, header, format) of an r_s row, for compare.markdown / write_table
RS_COLUMNS = (
    ("r_s_m", "r_s (m)", "{:+.2f}"),
    ("termination", "termination", "{}"),
    ("max_roll_deg", "max abs roll (deg)", "{:.4g}"),
    ("roll_ratio_prev", "roll ratio previous/this", "{:.3g}"),
    ("max_dx_mm", "max abs dx (mm)", "{:.4g}"),
    ("max_dy_mm", "max abs dy (mm)", "{:.4g}"),
    ("ee_max_error_mm", "EE max error (mm)", "{:.3g}"),
    ("slider_min_mm", "qc min (mm)", "{:.3g}"),
    ("slider_max_mm", "qc max (mm)", "{:.3g}"),
    ("mechanism_max_speed", "max abs qc speed (m/s)", "{:.3g}"),
)


def with_rs(scenario, rs: float, body: str = "battery"):
    """The scenario with the battery's joint origin at body height ``rs`` (m), x unchanged (0)."""
    model = scenario.model
    joint = model.body(body).joint
    return scenario.replace(model=model.with_body(body, joint=dataclasses.replace(joint, origin=(0.0, rs))))


def rs_study(values=RS_VALUES, duration: float = 19.0, name: str = "sliding-battery"):
    """Max |roll| and UAV drift of the static sliding battery against r_s (study §2.2, R4).

    Parameters
    ----------
    values : sequence of float
        r_s, m (positive: the rail above the UAV CoG), in the order the rows come back.
    duration : float
        Figure-eight period and run length, s (the study's 19 or 10).
    name : str
        The preset varied (its battery body is ``battery``, on a slider along body x).

    Returns
    -------
    list of dict
        One row per r_s with the :func:`aerobalance.compare.metrics` keys plus ``r_s_m``, the
        slider excursion ``slider_min_mm``/``slider_max_mm`` and ``roll_ratio_prev``, the
        previous row's max |roll| over this one's (> 1: the roll fell).
    """
    base = preset(name, duration=duration)
    rows = []
    for rs in values:
        result = simulate(with_rs(base, float(rs)).replace(name=f"{name} r_s={rs:+.2f} m"))
        row = {"r_s_m": float(rs), **metrics(result)}
        row["slider_min_mm"], row["slider_max_mm"] = (1e3 * v for v in result.summary["joint_range"]["qc"])
        row["roll_ratio_prev"] = ratio(rows[-1]["max_roll_deg"], row["max_roll_deg"]) if rows else float("nan")
        rows.append(row)
    return rows
