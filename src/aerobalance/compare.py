"""Summary metrics of several runs side by side, with ratios to a baseline (no matplotlib here).

The study compares its mechanisms by the peak roll and the UAV's horizontal drift over the
same figure-eight (study §2.2–3.3; claims R1–R13 in reference/parameters-and-corrections.md
§6 are such ratios). :func:`compare` runs the scenarios and returns one row per run;
:data:`COLUMNS` lays the rows out (:mod:`aerobalance.tables`).
"""

from __future__ import annotations

import math

from .simulate import simulate

# (key, header, format) of a comparison row; units are in the headers
COLUMNS = (
    ("preset", "preset", "{}"),
    ("duration_s", "run (s)", "{:g}"),
    ("trajectory_s", "trajectory (s)", "{:g}"),
    ("termination", "termination", "{}"),
    ("max_roll_deg", "max abs roll (deg)", "{:.4g}"),
    ("max_dx_mm", "max abs dx (mm)", "{:.4g}"),
    ("max_dy_mm", "max abs dy (mm)", "{:.4g}"),
    ("ee_max_error_mm", "EE max error (mm)", "{:.3g}"),
    ("max_arm_speed_rad_s", "max arm joint speed (rad/s)", "{:.3g}"),
    ("mechanism_joint", "mechanism joint", "{}"),
    ("mechanism_max_speed", "its max speed (SI)", "{:.3g}"),
    ("roll_ratio", "roll ratio baseline/preset", "{:.3g}"),
    ("dx_ratio", "dx ratio baseline/preset", "{:.3g}"),
)


def arm_joints(scenario) -> tuple[str, ...]:
    """Joints that move the arm's links (the ``cog`` body set, docs/design.md: body sets)."""
    arm = set(scenario.bodies.cog)
    return tuple(b.joint.name for b in scenario.model.moving_bodies if b.name in arm)


def metrics(result) -> dict:
    """One row of the summary metrics of a run, in deg, mm, rad/s (mechanism joint: rad/s or m/s).

    The mechanism column is the fastest joint outside the arm (slider, pendulum, counterweight
    arm, wheel), named with its unit; ``—`` when there is none.
    """
    s, summary = result.scenario, result.summary
    speeds = summary["max_joint_speed"]
    arm = arm_joints(s)
    others = [j for j in speeds if j not in arm]
    fastest = max(others, key=lambda j: speeds[j]) if others else None
    unit = {"revolute": "rad/s", "prismatic": "m/s"}
    return {
        "preset": s.name,
        "duration_s": s.run_duration,
        # a scenario file's --duration changes the run length only, not its trajectory: show both
        "trajectory_s": s.trajectory.duration,
        "termination": summary["termination"]
        if result.termination == "completed"
        else f"{summary['termination']} at {summary['simulated_time']:.2f} s",
        "max_roll_deg": summary["max_abs_roll_deg"],
        "max_dx_mm": 1e3 * summary["max_abs_dx"],
        "max_dy_mm": 1e3 * summary["max_abs_dy"],
        "ee_max_error_mm": 1e3 * summary["ee_max_error"],
        "max_arm_speed_rad_s": max((speeds[j] for j in arm), default=0.0),
        "mechanism_joint": f"{fastest} ({unit[s.model.joint_body(fastest).joint.type]})" if fastest else "—",
        "mechanism_max_speed": speeds[fastest] if fastest else math.nan,
    }


def ratio(num: float, den: float) -> float:
    """num/den, inf for a zero denominator (a preset that removes the effect entirely)."""
    return num / den if den else math.inf


def compare(scenarios, baseline):
    """Run ``baseline`` and ``scenarios``; rows (baseline first) and the results, in the same order.

    Parameters
    ----------
    scenarios : sequence of Scenario
    baseline : Scenario
        Its max |roll| and max |Δx| are divided by each row's: a ratio > 1 means the row beats
        the baseline by that factor. It is run once even if it is also in ``scenarios``.
    """
    runs = [baseline] + [s for s in scenarios if s.hash() != baseline.hash()]
    results = [simulate(s) for s in runs]
    rows = [metrics(r) for r in results]
    base = rows[0]
    for row in rows:
        row["roll_ratio"] = ratio(base["max_roll_deg"], row["max_roll_deg"])
        row["dx_ratio"] = ratio(base["max_dx_mm"], row["max_dx_mm"])
    return rows, results
