"""Parameter studies of the reference study (no matplotlib here).

:func:`rs_study` is the study's r_s study (§2.2, claim R4): the static sliding battery with its
rail at body height r_s ∈ {+0.06 … −0.06} m; the study finds the roll falls monotonically as
r_s decreases (a battery below the UAV CoG helps) and keeps −0.03 m as a compromise with
ground clearance. It is the sweep spec ``rs_study`` shipped in :mod:`aerobalance.sweep` (one
definition for ``aerobalance rs-study``, ``aerobalance sweep rs_study``, the report and the claim
tests), run in this process.
"""

from __future__ import annotations

from .compare import ratio
from .sweep import run_chunk, shipped_spec, spec_from_dict

RS_SPEC = "rs_study"
RS_PATH = "model.bodies.battery.joint.origin[1]"  # r_s, the slider rail's height in the UAV frame

# (key, header, format) of an r_s row (aerobalance.tables)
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


def rs_spec(values=None, duration: float = 19.0, name: str = "sliding-battery", scheme: str | None = None):
    """The shipped ``rs_study`` sweep spec, with its r_s values, period, preset or scheme changed."""
    d = shipped_spec(RS_SPEC)
    d.update(base=name, duration=duration)
    if values is not None:
        (param,) = d["parameters"]
        param["values"] = [float(v) for v in values]
    if scheme is not None:
        d["parameters"].append({"path": "scheme", "values": [scheme]})
    return spec_from_dict(d, name=RS_SPEC)


def rs_study(values=None, duration: float = 19.0, name: str = "sliding-battery", scheme: str | None = None):
    """Max |roll| and UAV drift of the static sliding battery against r_s (study §2.2, R4).

    Parameters
    ----------
    values : sequence of float, optional
        r_s, m (positive: the rail above the UAV CoG), in the order the rows come back; default
        the study's, as the shipped spec lists them.
    duration : float
        Figure-eight period and run length, s (the study's 19 or 10).
    name : str
        The preset varied (its battery body is ``battery``, on a slider ``qc`` along body x).
    scheme : str, optional
        The time-stepping scheme of every run (default: the scenario default).

    Returns
    -------
    list of dict
        One row per r_s: ``r_s_m``, ``duration_s``, ``termination``, max |roll| (deg), max |Δx|,
        |Δy| and EE error (mm), the slider excursion ``slider_min_mm``/``slider_max_mm``, its peak
        speed ``mechanism_max_speed`` (m/s) and ``roll_ratio_prev``, the previous row's max |roll|
        over this one's (> 1: the roll fell).
    """
    spec = rs_spec(values, duration, name, scheme)
    records = run_chunk(spec.base_dict, [(r.index, r.run_id, r.values) for r in spec.runs()], spec.metrics)
    rows = []
    for rec in records:
        m = rec["metrics"]
        ended = m["termination"]
        row = {
            "r_s_m": rec["values"][RS_PATH],
            "duration_s": float(duration),
            "termination": ended
            if ended == "completed"
            else (f"{ended}: {rec['error']}" if rec["error"] else f"{ended} at {m['simulated_time']:.2f} s"),
            "max_roll_deg": m["max_abs_roll_deg"],
            "max_dx_mm": 1e3 * m["max_abs_dx"],
            "max_dy_mm": 1e3 * m["max_abs_dy"],
            "ee_max_error_mm": 1e3 * m["ee_max_error"],
            "slider_min_mm": 1e3 * m["joint_range.qc[0]"],
            "slider_max_mm": 1e3 * m["joint_range.qc[1]"],
            "mechanism_max_speed": m["max_joint_speed.qc"],
        }
        row["roll_ratio_prev"] = ratio(rows[-1]["max_roll_deg"], row["max_roll_deg"]) if rows else float("nan")
        rows.append(row)
    return rows
