"""Payload picking (study §5; DESIGN §3.8): the ``pick/<configuration>`` presets.

The payload itself is scenario data (:class:`aerobalance.scenario.Payload`: mass, contact
stiffness, grasp time) and its force is computed inside the compiled loop
(:func:`aerobalance.kernel.run_k`): before the grasp it rests on its contact spring and exerts
nothing on the end-effector; from the grasp on its force on the end-effector is
F = m_l (g⃗ − a_e) + F_con with F_con = (0, max(0, k_s (y_s − y_e))) (study eqs 5.1.1–5.1.2,
with the weight's sign corrected), a_e the end-effector acceleration by backward difference,
and y_s = y_grasp + m_l g / k_s so that the payload rests in equilibrium at the grasp point.
F enters the momentum update and the zero-reaction-torque target as an external force.

This module registers one picking preset per configuration the study compares in §5.3 (and
``initial-2r``, which the study reports unstable): the base preset with the
:class:`~aerobalance.trajectories.picking.Picking` trajectory, the default payload and an
end-effector error stop; static batteries also balance the held load. :mod:`aerobalance.presets`
imports it at its end.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from . import presets
from .balancing import StaticSlider
from .model.core import field_error
from .scenario import Payload, Stops
from .trajectories.picking import Picking

# the configurations of study §5.3, in its order (Fig. 5.3 b, d, f, h, j, l), then initial-2r
PICK_CONFIGS = ("sliding-battery", "dynamic-sliding-battery", "initial-3r", "arm-on-slider",
                "sliding-battery-3r", "arm-on-slider-3r", "initial-2r")
PREFIX = "pick/"
# m: a picking run whose end-effector leaves its path by this much has failed (the redundant
# arms can drift into a singular configuration and spin the joints without the condition
# estimate tripping); tracking errors of runs that work are below 0.1 mm
EE_ERROR_STOP = 0.01


def pick_name(config: str) -> str:
    """'arm-on-slider' or 'pick/arm-on-slider' -> 'pick/arm-on-slider'."""
    return config if config.startswith(PREFIX) else PREFIX + config


def _builder(base: str):
    build = presets.PRESETS[base][2]

    def pick():
        fields = build()
        stops = replace(fields.get("stops", Stops()), ee_error=EE_ERROR_STOP)
        # the static battery balances the held load too (study §5.3: it must "compensate the
        # increasing mass of the end-effector + load"); without it the payload's whole moment
        # reaches the UAV and R27 comes out 23× instead of about 2×
        laws = tuple(replace(law, payload=True) if isinstance(law, StaticSlider) else law
                     for law in fields.get("laws", ()))
        return dict(fields, laws=laws, trajectory=Picking(), payload=Payload(), stops=stops)
    return pick


for _base in PICK_CONFIGS:
    _section, _description, _ = presets.PRESETS[_base]
    presets.PRESETS[pick_name(_base)] = (
        "5", f"load picking (0.5 kg, grasp at 8.5 s, 20 s) with {_base} (§{_section}): {_description}",
        _builder(_base))


def run_picks(configs=PICK_CONFIGS):
    """Simulate the picking preset of each configuration; returns the Results in order."""
    from .simulate import simulate
    for c in configs:
        if pick_name(c) not in presets.PRESETS:
            raise field_error("config", f"one of {', '.join(PICK_CONFIGS)}", c)
    return [simulate(presets.preset(pick_name(c))) for c in configs]


def pick_table(results, reference="sliding-battery"):
    """One row per run (study §5.3): lift-off, roll extremes and ratios, altitude and x excursions.

    ``ratio`` is max |roll| over that of the ``reference`` configuration's run (the first run
    if it is not among them). Angles in degrees, lengths in mm, times in s.
    """
    by_name = {r.scenario.name: r for r in results}
    ref = by_name.get(pick_name(reference), results[0])
    ref_roll = ref.summary["max_abs_roll_deg"]
    rows = []
    for r in results:
        s = r.summary
        rows.append({
            "config": r.scenario.name.removeprefix(PREFIX),
            "termination": s["termination"] + ("" if s["termination"] == "completed"
                                               else f" at {s['simulated_time']:.3f} s"),
            "lift_off_s": s.get("lift_off_time"),
            "max_roll_deg": math.degrees(s["max_roll"]),
            "min_roll_deg": math.degrees(s["min_roll"]),
            "max_abs_roll_deg": s["max_abs_roll_deg"],
            f"ratio_to_{ref.scenario.name.removeprefix(PREFIX)}": (s["max_abs_roll_deg"] / ref_roll
                                                                  if ref_roll > 0 else math.inf),
            "altitude_loss_mm": 1e3 * max(0.0, float(np.max(r.q0[1] - r["y"]))),
            "max_abs_dx_mm": 1e3 * s["max_abs_dx"],
            "ee_max_error_mm": 1e3 * s["ee_max_error"],
            "within_velocity_limits": "no" if s["joints_over_speed_limit"] else "yes",
            "joints_over_speed_limit": " ".join(s["joints_over_speed_limit"]),
        })
    return rows
