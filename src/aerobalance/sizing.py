"""Actuator sizing: what each joint's actuator must deliver over a task (docs/sizing.md).

One row per joint of a run: the stroke or angle range used, the peak and RMS force or torque (the
inverse dynamics' ``tau_<joint>`` column: study §3.1, §3.3; docs/equations.md, "Inverse dynamics"),
the peak speed, the peak mechanical power |τ q̇|, the energy drawn over the task ∫ |τ q̇| dt (no
regeneration) and the net work ∫ τ q̇ dt, and the margins against the model's limits. The row's
``catalogue`` line is what a mechanical designer takes to a catalogue. Computing only; the
command is :mod:`aerobalance.commands.size`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .results import Result

# the tasks of `aerobalance size`: (label, figure-eight period in s, or None for the picking path)
TASKS = {
    "figure-eight": (("figure-eight 19 s", 19.0), ("figure-eight 10 s", 10.0)),
    "pick": (("pick", None),),
}
TASKS["both"] = TASKS["figure-eight"] + TASKS["pick"]


@dataclass(frozen=True)
class JointSizing:
    """What one joint's actuator delivered over one run (SI units: m or rad, N or N·m, W, J)."""

    configuration: str
    task: str
    joint: str
    kind: str  # "linear" (prismatic joint) or "rotary" (revolute)
    range_min: float
    range_max: float
    stroke: float  # max − min of the joint coordinate, m or rad
    peak_effort: float  # max |τ|, N or N·m
    rms_effort: float  # N or N·m: what a motor must sustain (its continuous rating)
    peak_speed: float  # m/s or rad/s
    peak_power: float  # max |τ q̇|, W
    energy: float  # ∫ |τ q̇| dt, J: drawn, none recovered
    net_work: float  # ∫ τ q̇ dt, J
    position_margin: float | None  # distance to the nearer position limit (< 0: violated); None: no limit
    speed_margin: float | None  # speed limit − peak speed (< 0: violated); None: no limit
    completed: bool  # the run completed its task (else the figures cover the part it ran)
    continuous: bool  # a rotary joint without position limits that turned more than once (a wheel)

    @property
    def catalogue(self) -> str:
        """The requirement in a catalogue's terms, e.g. "linear actuator: ≥ 0.2 m stroke, …"."""
        if self.kind == "linear":
            return (
                f"linear actuator: ≥ {1e3 * self.stroke:.3g} mm stroke, ≥ {self.peak_effort:.3g} N peak "
                f"({self.rms_effort:.3g} N continuous) at ≥ {self.peak_speed:.3g} m/s, ≥ {self.peak_power:.3g} W"
            )
        rpm = self.peak_speed * 60 / (2 * math.pi)
        travel = "continuous rotation" if self.continuous else f"≥ {math.degrees(self.stroke):.3g}° range"
        return (
            f"rotary actuator: {travel}, ≥ {self.peak_effort:.3g} N·m peak "
            f"({self.rms_effort:.3g} N·m continuous) at ≥ {self.peak_speed:.3g} rad/s ({rpm:.3g} rpm), "
            f"≥ {self.peak_power:.3g} W"
        )

    def row(self) -> dict:
        return {**asdict(self), "catalogue": self.catalogue}


def size_joints(result: Result, task: str) -> list[JointSizing]:
    """The sizing rows of every moving joint of one run with inverse dynamics (``tau`` logged)."""
    dt = result.scenario.dt
    law_limits = {j: v for law in result.scenario.laws for j, v in law.speed_limits().items()}
    rows = []
    for body in result.model.moving_bodies:
        joint = body.joint
        name = joint.name
        assert name is not None  # a moving joint has a coordinate name
        q, qd, tau = result[name], result[f"{name}_vel"], result[f"tau_{name}"]
        if np.isnan(tau).any():
            raise ValueError(f"{result.scenario.name}: sizing needs the inverse dynamics (tau_{name} is NaN)")
        power = tau * qd
        lo, hi = float(q.min()), float(q.max())
        peak_speed = float(np.abs(qd).max())
        limits = joint.position_limits
        speed_limit = joint.velocity_limit or law_limits.get(name)
        rows.append(
            JointSizing(
                configuration=result.scenario.name,
                task=task,
                joint=name,
                kind="linear" if joint.type == "prismatic" else "rotary",
                range_min=lo,
                range_max=hi,
                stroke=hi - lo,
                peak_effort=float(np.abs(tau).max()),
                rms_effort=float(np.sqrt(np.mean(tau**2))),
                peak_speed=peak_speed,
                peak_power=float(np.abs(power).max()),
                energy=float(np.abs(power).sum() * dt),
                net_work=float(power.sum() * dt),
                position_margin=None if limits is None else min(lo - limits[0], limits[1] - hi),
                speed_margin=None if speed_limit is None else speed_limit - peak_speed,
                completed=result.termination == "completed",
                continuous=joint.type == "revolute" and limits is None and hi - lo > 2 * math.pi,
            )
        )
    return rows


def size(configurations: list[str], task: str = "both") -> list[JointSizing]:
    """Sizing rows of every joint of each configuration (a preset name, ``pick/`` prefix optional)
    over the task's runs (:data:`TASKS`)."""
    from .presets import preset, preset_names
    from .simulate import simulate

    if task not in TASKS:
        from .model.core import field_error

        raise field_error("--task", f"one of {', '.join(TASKS)}", task)
    rows = []
    for config in configurations:
        base = config.removeprefix("pick/")
        for label, period in TASKS[task]:
            name = base if period is not None else f"pick/{base}"
            if period is None and name not in preset_names():
                continue  # a configuration without a picking preset is sized on the figure-eights
            scenario = preset(name) if period is None else preset(name, duration=period)
            rows += size_joints(simulate(scenario), label)
    return rows


def worst_case(rows: list[JointSizing]) -> list[dict]:
    """One row per configuration and joint: the largest demand over its tasks (the smallest
    margins), and the task that set the peak force or torque; the picking preset's rows count
    for its base configuration."""
    groups: dict[tuple[str, str], list[JointSizing]] = {}
    for s in rows:
        groups.setdefault((s.configuration.removeprefix("pick/"), s.joint), []).append(s)
    out = []
    for (config, joint), group in groups.items():
        worst = max(group, key=lambda s: s.peak_effort)

        def most(field: str, group=group) -> float:
            return max(getattr(s, field) for s in group)

        def least(field: str, group=group) -> float | None:
            values = [getattr(s, field) for s in group if getattr(s, field) is not None]
            return min(values) if values else None

        out.append(
            {
                "configuration": config,
                "joint": joint,
                "kind": worst.kind,
                "stroke": most("stroke"),
                "peak_effort": worst.peak_effort,
                "peak_task": worst.task,
                "rms_effort": most("rms_effort"),
                "peak_speed": most("peak_speed"),
                "peak_power": most("peak_power"),
                "energy": most("energy"),
                "position_margin": least("position_margin"),
                "speed_margin": least("speed_margin"),
                "completed": all(s.completed for s in group),
            }
        )
    return out
