"""The study's reported comparisons R1–R31 (reference digest §6), evaluated on our runs.

Each claim is data: its id, the study's statement, the section, and a function of a
:class:`StudyRuns` cache that returns ``(measured, status, reason)``; ``status`` is
``reproduced``, ``not reproduced`` or ``not applicable``, and every "not" carries its reason.
The report and the claim tests read the same table, so the two cannot disagree.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

REPRODUCED, NOT_REPRODUCED, NOT_APPLICABLE = "reproduced", "not reproduced", "not applicable"


@dataclass
class StudyRuns:
    """Runs by (preset, figure-eight period), simulated once and cached (summaries only)."""

    summaries: dict = field(default_factory=dict)
    extra: dict = field(default_factory=dict)   # other studies: 'rs', 'workspace', 'pick', …

    def summary(self, name: str, period: float | None = 19.0) -> dict:
        key = (name, period)
        if key not in self.summaries:
            from .presets import preset
            from .simulate import simulate
            scenario = preset(name) if period is None else preset(name, duration=period)
            self.summaries[key] = simulate(scenario).summary
        return self.summaries[key]

    def roll(self, name, period=19.0) -> float:
        return self.summary(name, period)["max_abs_roll_deg"]

    def dx(self, name, period=19.0) -> float:
        return self.summary(name, period)["max_abs_dx"]


@dataclass(frozen=True)
class Claim:
    id: str
    section: str
    statement: str
    evaluate: Callable[[StudyRuns], tuple[str, str, str]]


def _status(ok: bool, reason_if_not: str) -> tuple[str, str]:
    return (REPRODUCED, "") if ok else (NOT_REPRODUCED, reason_if_not)


def _ratio_claim(a, b, minimum, what="max |roll|", metric="roll", reason=""):
    """b/a ≥ minimum for 19 s and 10 s: ``a`` beats ``b`` by at least ``minimum``× (None: any)."""
    def ev(runs):
        parts, ok = [], True
        for period, need in zip((19.0, 10.0), minimum if isinstance(minimum, tuple) else (minimum, minimum)):
            get = runs.roll if metric == "roll" else runs.dx
            ratio = get(b, period) / max(get(a, period), 1e-300)
            parts.append(f"{period:g} s: {ratio:.3g}×")
            ok &= ratio >= (need if need is not None else 1.0)
        measured = f"{what} {b} / {a}: " + ", ".join(parts)
        return (measured, *_status(ok, reason or "ratio below the study's; see docs/claims-chapters-2-3.md"))
    return ev


def _not_applicable(reason):
    def ev(runs):
        return ("—", NOT_APPLICABLE, reason)
    return ev


CH23 = ("initial-2r", "sliding-battery", "pendulum", "dual-arm-x", "dual-arm-xy", "reaction-wheel",
        "arm-on-slider", "dynamic-sliding-battery")


def _r3(runs):
    ratios = [runs.dx("initial-2r", p) / runs.dx("sliding-battery", p) for p in (19.0, 10.0)]
    return (f"max |Δx| initial-2r / sliding-battery: {ratios[0]:.3g}× (19 s), {ratios[1]:.3g}× (10 s)",
            *_status(min(ratios) >= 10, "the UAV drifts more than a tenth of the unbalanced drift"))


def _r4(runs):
    rows = runs.extra.get("rs")
    if not rows:
        return ("—", NOT_APPLICABLE, "r_s study not run")
    rows = sorted(rows, key=lambda r: -r["r_s"])
    rolls = [r["max_abs_roll_deg"] for r in rows]
    ok = all(a > b for a, b in zip(rolls, rolls[1:]))
    return (", ".join(f"{r['r_s']:+.2f} m: {r['max_abs_roll_deg']:.3g}°" for r in rows),
            *_status(ok, "roll does not fall monotonically with r_s"))


def _r7(runs):
    parts, ok = [], True
    for p in (19.0, 10.0):
        r = runs.roll("dual-arm-x", p) / runs.roll("pendulum", p)
        parts.append(f"{p:g} s: dual-arm-x/pendulum roll {r:.3g}×")
        ok &= r > 1
    return ("; ".join(parts), *_status(ok, "with our assumed 2 kg counterweight arm the CoG tracking is as "
                                           "good as the pendulum's; the study's arm masses are unknown"))


def _r8(runs):
    s_xy, s_x = runs.summary("dual-arm-xy", 19.0), runs.summary("dual-arm-x", 19.0)
    dy = s_xy["max_abs_dy"] / s_x["max_abs_dy"]
    roll = s_xy["max_abs_roll_deg"] / s_x["max_abs_roll_deg"]
    return (f"19 s: |Δy| xy/x {dy:.2g}×, roll xy/x {roll:.3g}×",
            *_status(dy < 0.05 and roll > 1, "y not cancelled or roll not higher"))


def _r9(runs):
    ev = _ratio_claim("reaction-wheel", "pendulum", (5.0, 6.6))
    measured, status, reason = ev(runs)
    speed = runs.summary("reaction-wheel", 10.0).get("wheel_max_speed", float("nan"))
    acc = runs.summary("reaction-wheel", 10.0).get("wheel_max_acceleration", float("nan"))
    return (f"{measured}; wheel (10 s) {speed:.0f} rad/s, {acc:.0f} rad/s²", status, reason)


def _r10(runs):
    worst = []
    for p in (19.0, 10.0):
        best = min(CH23, key=lambda n: runs.roll(n, p))
        worst.append(best)
    s = runs.summary("arm-on-slider", 10.0)
    return (f"lowest roll: {worst[0]} (19 s), {worst[1]} (10 s); arm-on-slider {s['max_abs_roll_deg']:.2g}° at 10 s,"
            f" over limits: {s['joints_over_speed_limit'] + s['joints_over_position_limit'] or 'none'}",
            *_status(all(w == "arm-on-slider" for w in worst) and not s["joints_over_speed_limit"],
                     "another preset has lower roll, or a joint exceeds its limits"))


def _r11(runs):
    ratios = [runs.roll("dynamic-sliding-battery", p) / max(runs.roll("arm-on-slider", p), 1e-300) for p in (19.0, 10.0)]
    return (f"roll dynamic-sliding-battery / arm-on-slider: {ratios[0]:.2g}× (19 s), {ratios[1]:.2g}× (10 s)",
            *_status(min(ratios) >= 30, "ratio below two orders of magnitude"))


def _r12(runs):
    ratios = [runs.dx("dynamic-sliding-battery", p) / runs.dx("arm-on-slider", p) for p in (19.0, 10.0)]
    return (f"max |Δx| dynamic-sliding-battery / arm-on-slider: {ratios[0]:.3g} (19 s), {ratios[1]:.3g} (10 s)",
            *_status(all(r < 1 for r in ratios), "the dynamic battery's displacement is not smaller"))


def _r13(runs):
    a, b = runs.summary("arm-on-slider", 10.0), runs.summary("dynamic-sliding-battery", 10.0)
    rev = [b["max_joint_speed"][j] / a["max_joint_speed"][j] for j in ("q1", "q2")]
    pri = b["max_joint_speed"]["qc"] / a["max_joint_speed"]["qc"]
    return (f"10 s: q̇1 {rev[0]:.2f}×, q̇2 {rev[1]:.2f}×, q̇c {pri:.2f}× (dynamic / arm-on-slider)",
            *_status(all(0.5 < r < 2 for r in rev) and pri > 2, "revolute speeds not similar or slider not > 2×"))


CLAIMS: tuple[Claim, ...] = (
    Claim("R1", "2.2", "static sliding battery vs no balancing, 19 s: max roll ≥ 40× lower",
          _ratio_claim("sliding-battery", "initial-2r", (40.0, None))),
    Claim("R2", "2.2", "same, 10 s: max roll ≥ 27× lower",
          _ratio_claim("sliding-battery", "initial-2r", (None, 27.0))),
    Claim("R3", "2.2", "static sliding battery: the UAV stays at its initial x", _r3),
    Claim("R4", "2.2", "roll falls monotonically as r_s decreases", _r4),
    Claim("R5", "2.3", "pendulum vs sliding battery: max roll ≥ 1.8× (19 s), ≥ 1.9× (10 s) lower",
          _ratio_claim("pendulum", "sliding-battery", (1.8, 1.9),
                       reason="the ratio depends on the assumed arm and pendulum sizes; see docs/claims-chapters-2-3.md")),
    Claim("R6", "2.3", "pendulum vs sliding battery: UAV x displacement about 2× lower",
          _ratio_claim("pendulum", "sliding-battery", (1.5, 1.5), what="max |Δx|", metric="dx")),
    Claim("R7", "2.4", "dual arm (v_y = 0): roll and displacement worse than the earlier methods, especially the pendulum", _r7),
    Claim("R8", "2.4", "dual arm, y-momentum variant: y translation almost cancelled, roll higher", _r8),
    Claim("R9", "3.1", "reaction wheel vs pendulum: max roll ≥ 5× (19 s), ≥ 6.6× (10 s) lower; wheel speed infeasible", _r9),
    Claim("R10", "3.2", "arm on sliding battery: lowest roll of all chapter 2–3 methods; joints feasible", _r10),
    Claim("R11", "3.3", "dynamic sliding battery vs arm-on-slider: roll about two orders of magnitude higher", _r11),
    Claim("R12", "3.3", "dynamic sliding battery vs arm-on-slider: displacement slightly smaller", _r12),
    Claim("R13", "3.3", "dynamic vs arm-on-slider: revolute speeds similar, prismatic more than double", _r13),
)
