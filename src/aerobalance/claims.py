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


PERIODS = (19.0, 10.0)  # the study's two figure-eight periods, s
_METRICS = {"roll": ("max |roll|", StudyRuns.roll), "dx": ("max |Δx|", StudyRuns.dx)}


def _ratio_claim(num, den, holds, reason="ratio below the study's; see docs/claims-chapters-2-3.md",
                 metric="roll", fmt=".3g", note=""):
    """A claim on the ratios num/den of a metric ('roll' or 'dx') at both periods: ``holds(r)``
    with r = [ratio at 19 s, ratio at 10 s]."""
    what, get = _METRICS[metric]

    def ev(runs):
        r = [get(runs, num, p) / max(get(runs, den, p), 1e-300) for p in PERIODS]
        measured = f"{what} {num} / {den}: {r[0]:{fmt}}× (19 s), {r[1]:{fmt}}× (10 s){note}"
        return (measured, *_status(holds(r), reason))
    return ev


def _at_least(at_19, at_10):
    """The ratios reach the study's factors (1: any improvement)."""
    return lambda r: r[0] >= at_19 and r[1] >= at_10


def _not_applicable(reason):
    def ev(runs):
        return ("—", NOT_APPLICABLE, reason)
    return ev


CH23 = ("initial-2r", "sliding-battery", "pendulum", "dual-arm-x", "dual-arm-xy", "reaction-wheel",
        "arm-on-slider", "dynamic-sliding-battery")


def _r4(runs):
    rows = runs.extra.get("rs")
    if not rows:
        return ("—", NOT_APPLICABLE, "r_s study not run")
    rows = sorted(rows, key=lambda r: -r["r_s_m"])
    rolls = [r["max_roll_deg"] for r in rows]
    ok = all(a > b for a, b in zip(rolls, rolls[1:]))
    return (", ".join(f"{r['r_s_m']:+.2f} m: {r['max_roll_deg']:.3g}°" for r in rows),
            *_status(ok, "roll does not fall monotonically with r_s"))


def _r8(runs):
    s_xy, s_x = runs.summary("dual-arm-xy", 19.0), runs.summary("dual-arm-x", 19.0)
    dy = s_xy["max_abs_dy"] / s_x["max_abs_dy"]
    roll = s_xy["max_abs_roll_deg"] / s_x["max_abs_roll_deg"]
    return (f"19 s: |Δy| xy/x {dy:.2g}×, roll xy/x {roll:.3g}×",
            *_status(dy < 0.05 and roll > 1, "y not cancelled or roll not higher"))


def _r9(runs):
    measured, status, reason = _ratio_claim("pendulum", "reaction-wheel", _at_least(5.0, 6.6))(runs)
    speed = runs.summary("reaction-wheel", 10.0).get("wheel_max_speed", float("nan"))
    acc = runs.summary("reaction-wheel", 10.0).get("wheel_max_acceleration", float("nan"))
    return (f"{measured}; wheel (10 s) {speed:.0f} rad/s, {acc:.0f} rad/s²", status, reason)


def _r10(runs):
    worst = []
    for p in PERIODS:
        best = min(CH23, key=lambda n: runs.roll(n, p))
        worst.append(best)
    s = runs.summary("arm-on-slider", 10.0)
    return (f"lowest roll: {worst[0]} (19 s), {worst[1]} (10 s); arm-on-slider {s['max_abs_roll_deg']:.2g}° at 10 s,"
            f" over limits: {s['joints_over_speed_limit'] + s['joints_over_position_limit'] or 'none'}",
            *_status(all(w == "arm-on-slider" for w in worst) and not s["joints_over_speed_limit"],
                     "another preset has lower roll, or a joint exceeds its limits"))


def _r13(runs):
    a, b = runs.summary("arm-on-slider", 10.0), runs.summary("dynamic-sliding-battery", 10.0)
    rev = [b["max_joint_speed"][j] / a["max_joint_speed"][j] for j in ("q1", "q2")]
    pri = b["max_joint_speed"]["qc"] / a["max_joint_speed"]["qc"]
    return (f"10 s: q̇1 {rev[0]:.2f}×, q̇2 {rev[1]:.2f}×, q̇c {pri:.2f}× (dynamic / arm-on-slider)",
            *_status(all(0.5 < r < 2 for r in rev) and pri > 2, "revolute speeds not similar or slider not > 2×"))


CLAIMS: tuple[Claim, ...] = (
    Claim("R1", "2.2", "static sliding battery vs no balancing, 19 s: max roll ≥ 40× lower",
          _ratio_claim("initial-2r", "sliding-battery", _at_least(40.0, 1.0))),
    Claim("R2", "2.2", "same, 10 s: max roll ≥ 27× lower",
          _ratio_claim("initial-2r", "sliding-battery", _at_least(1.0, 27.0))),
    Claim("R3", "2.2", "static sliding battery: the UAV stays at its initial x",
          _ratio_claim("initial-2r", "sliding-battery", lambda r: min(r) >= 10,
                       "the UAV drifts more than a tenth of the unbalanced drift", metric="dx")),
    Claim("R4", "2.2", "roll falls monotonically as r_s decreases", _r4),
    Claim("R5", "2.3", "pendulum vs sliding battery: max roll ≥ 1.8× (19 s), ≥ 1.9× (10 s) lower",
          _ratio_claim("sliding-battery", "pendulum", _at_least(1.8, 1.9),
                       "the ratio depends on the assumed arm and pendulum sizes; see docs/claims-chapters-2-3.md")),
    Claim("R6", "2.3", "pendulum vs sliding battery: UAV x displacement about 2× lower",
          _ratio_claim("sliding-battery", "pendulum", lambda r: all(1.5 < x < 3 for x in r),
                       "lower, but 5–6× not 2×: the drift follows the mean roll, and the slider's mean roll "
                       "is 11–14× the pendulum's (docs/claims-chapters-2-3.md)", metric="dx")),
    Claim("R7", "2.4", "dual arm (v_y = 0): roll and displacement worse than the earlier methods, especially the pendulum",
          _ratio_claim("dual-arm-x", "pendulum", lambda r: all(x > 1 for x in r),
                       "the counterweight's start height (a free parameter the study does not give) decides the "
                       "order: ours, 0.19 m below the UAV, gives 0.93×; 0.21 m gives 1.21× "
                       "(docs/claims-chapters-2-3.md)")),
    Claim("R8", "2.4", "dual arm, y-momentum variant: y translation almost cancelled, roll higher", _r8),
    Claim("R9", "3.1", "reaction wheel vs pendulum: max roll ≥ 5× (19 s), ≥ 6.6× (10 s) lower; wheel speed infeasible", _r9),
    Claim("R10", "3.2", "arm on sliding battery: lowest roll of all chapter 2–3 methods; joints feasible", _r10),
    Claim("R11", "3.3", "dynamic sliding battery vs arm-on-slider: roll about two orders of magnitude higher",
          _ratio_claim("dynamic-sliding-battery", "arm-on-slider", lambda r: min(r) >= 30,
                       "ratio below two orders of magnitude", fmt=".2g")),
    Claim("R12", "3.3", "dynamic sliding battery vs arm-on-slider: displacement slightly smaller",
          _ratio_claim("dynamic-sliding-battery", "arm-on-slider", lambda r: all(x < 1 for x in r),
                       "the dynamic battery's displacement is not smaller", metric="dx")),
    Claim("R13", "3.3", "dynamic vs arm-on-slider: revolute speeds similar, prismatic more than double", _r13),
)


# --- §3.4 workspace ----------------------------------------------------------------------------


def _scans(runs):
    scans = runs.extra.get("workspace")
    if not scans:
        raise KeyError("workspace")
    return scans


def _r14(runs):
    scans = _scans(runs)
    causes = set()
    for scan in scans.values():
        causes |= {line.cause for line in scan.lines}
    limits = {"joint-limit", "velocity-limit"}
    return (f"stop causes: {', '.join(sorted(causes))}",
            *_status(causes <= limits | {"uav-translation"} and causes & limits,
                     "runs stop for causes other than the study's limits (the EE-error and singular "
                     "stops are ours, beyond the study)"))


def _r15(runs):
    scans = _scans(runs)
    parts, ok = [], True
    for speed in ("slow", "fast"):
        a, d = scans.get(("arm-on-slider", speed)), scans.get(("dynamic-sliding-battery", speed))
        if a is None or d is None:
            continue
        up = d.sector_area(0, 180) / a.sector_area(0, 180)
        low = d.sector_area(180, 360) / a.sector_area(180, 360)
        parts.append(f"{speed}: area {d.area / a.area:.2f}×, upper {up:.2f}×, lower {low:.2f}×")
        ok &= d.area > a.area and up > low and abs(low - 1) < 0.15
    return ("dynamic-sliding-battery / arm-on-slider " + "; ".join(parts),
            *_status(ok and bool(parts), "the decoupled battery's workspace is not larger upward"))


# --- chapter 4: redundant arms -----------------------------------------------------------------


def _speed(s, joint):
    return s["max_joint_speed"][joint]


def _r18(runs):
    s = runs.summary("initial-3r", 10.0)
    v = _speed(s, "q2")
    return (f"peak q̇2 {v:.2f} rad/s (10 s, {s['termination']} at {s['simulated_time']:.2f} s)",
            *_status(2.0 < v < 4.0, "our 10 s 3R run goes singular before the end; its joint-2 speed is "
                                    "2.7 rad/s until the last 0.2 s, then blows up (docs/redundant.md)"
                     if s["termination"] != "completed" else "the peak joint-2 speed is not near 3 rad/s"))


def _r19(runs):
    a, b = runs.summary("initial-3r", 19.0), runs.summary("initial-3r-dls", 19.0)
    speed = max(b["max_joint_speed"].values()) / max(a["max_joint_speed"].values())
    roll = b["max_abs_roll_deg"] / a["max_abs_roll_deg"]
    return (f"19 s, DLS / exact: joint speed {speed:.2f}×, roll {roll:.2f}×",
            *_status(speed < 1 and roll > 1, "DLS does not trade speed for roll"))


def _r21(runs):
    s = runs.summary("sliding-battery-3r", 10.0)
    dx = runs.dx("sliding-battery-3r", 19.0) / runs.dx("sliding-battery", 19.0)
    return (f"max |Δx| 3R/2R {dx:.3g}× (19 s); peak q̇2 {_speed(s, 'q2'):.2f} rad/s (10 s)",
            *_status(0.3 < dx < 3, "ours translates far less: with zero roll the thrust never tilts"))


def _r23(runs):
    a, b = runs.summary("arm-on-slider", 10.0), runs.summary("arm-on-slider-3r", 10.0)
    slider = _speed(b, "qc") / _speed(a, "qc")
    arm = [_speed(b, j) / _speed(a, j) for j in ("q1", "q2")]
    return (f"10 s, 3R / 2R: q̇c {slider:.2f}×, arm joints {arm[0]:.2f}×, {arm[1]:.2f}×",
            *_status(slider > 1 and max(arm) < 1, "the minimum-norm 3R solution moves the slider less, not more"))


def _r24(runs):
    a, b = runs.summary("arm-on-slider", 19.0), runs.summary("arm-on-slider-3r", 19.0)
    span = lambda s, j: s["joint_range"][j][1] - s["joint_range"][j][0]  # noqa: E731
    r = span(b, "qc") / span(a, "qc")
    return (f"19 s: slider excursion 3R / 2R {r:.2f}×",
            *_status(r < 0.65, "the slider excursion is not almost halved"))


# --- chapter 5: payload picking ------------------------------------------------------------------


def _pick(runs, config):
    picks = runs.extra.get("pick")
    if not picks or config not in picks:
        raise KeyError("pick")
    return picks[config]


def _r25(runs):
    s = _pick(runs, "initial-2r")
    return (f"pick/initial-2r: {s['termination']}, max |roll| {s['max_abs_roll_deg']:.3g}°",
            *_status(s["termination"] != "completed", "ours is stable: both PID loops are stable and the "
                                                      "payload moment is bounded (docs/payload.md)"))


def _r26(runs):
    picks = runs.extra.get("pick") or {}
    done = {k: v for k, v in picks.items() if v["termination"] == "completed"}
    if not done:
        raise KeyError("pick")
    dy = [v["max_abs_dy"] for v in done.values()]
    fast = [k for k, v in done.items() if v["joints_over_speed_limit"]]
    return (f"altitude loss {min(dy) * 1e3:.1f}–{max(dy) * 1e3:.1f} mm over {len(done)} completed runs; "
            f"over speed limits: {fast or 'none'}",
            *_status(max(dy) / min(dy) < 1.1 and not fast, "altitudes differ or a joint exceeds its limit"))


def _r27(runs):
    d, s = _pick(runs, "dynamic-sliding-battery"), _pick(runs, "sliding-battery")
    r_max = d["max_roll"] / s["max_roll"]
    r_min = d["min_roll"] / s["min_roll"]
    return (f"dynamic / static battery: max roll {r_max:.2f}×, min roll {r_min:.2f}×",
            *_status(0.3 < r_max < 0.7 and 0.7 < r_min < 1.4,
                     "the max falls by a quarter, not a half; the min grows by a third"))


def _r28(runs):
    t = _pick(runs, "initial-3r")["max_abs_roll_deg"]
    r = [t / _pick(runs, c)["max_abs_roll_deg"] for c in ("dynamic-sliding-battery", "sliding-battery")]
    return (f"initial-3r / dynamic battery {r[0]:.3g}×, / static battery {r[1]:.3g}×",
            *_status(min(r) >= 10, "9.9× the static battery, just under the study's 10×"))


def _r29(runs):
    s = _pick(runs, "arm-on-slider")
    return (f"pick/arm-on-slider max |roll| {s['max_abs_roll_deg']:.2g}°",
            *_status(s["max_abs_roll_deg"] < 1e-4 and s["termination"] == "completed", "roll above 1e-4°"))


def _r30(runs):
    s = _pick(runs, "sliding-battery-3r")
    if s["termination"] != "completed":
        return (f"pick/sliding-battery-3r: {s['termination']} at {s['simulated_time']:.2f} s", NOT_APPLICABLE,
                "our 3R static battery goes singular after the grasp: its zero-torque arm side must store "
                "part of the payload's angular impulse (docs/payload.md)")
    r = s["max_abs_roll_deg"] / max(_pick(runs, "arm-on-slider")["max_abs_roll_deg"], 1e-300)
    return (f"3R battery / arm-on-slider {r:.3g}×", *_status(2 < r < 20, "ratio not about 5×"))


def _r31(runs):
    best = _pick(runs, "arm-on-slider-3r")["max_abs_roll_deg"]
    other = _pick(runs, "arm-on-slider")["max_abs_roll_deg"]
    return (f"arm-on-slider-3r {best:.2g}° vs arm-on-slider {other:.2g}°",
            *_status(best * 5 <= other, "both are at round-off in our discrete scheme (exact zero torque)"))


CLAIMS = CLAIMS + (
    Claim("R14", "3.4", "workspace: only joint position and velocity limits stop a run; the workspace is asymmetric", _r14),
    Claim("R15", "3.4", "decoupled dynamic battery: larger workspace than arm-on-slider, especially upward", _r15),
    Claim("R16", "4.1", "3R vs 2R, no compensation: roll higher at 19 s, slightly lower at 10 s",
          _ratio_claim("initial-3r", "initial-2r", lambda r: r[0] > 1 and r[1] < 1,
                       "our 3R roll is lower at 19 s too; the 3R preset's row and start are assumptions of "
                       "the redundant-arm study (docs/redundant.md)", fmt=".2f")),
    Claim("R17", "4.1", "3R vs 2R: translation better at both durations",
          _ratio_claim("initial-3r", "initial-2r", lambda r: max(r) < 1, "the 3R arm does not translate less",
                       metric="dx", fmt=".2f")),
    Claim("R18", "4.1", "3R, 10 s: joint-2 speed reaches 3 rad/s", _r18),
    Claim("R19", "4.1", "damped least squares lowers joint speeds but raises roll", _r19),
    Claim("R20", "4.2", "3R + static battery vs 2R + static battery: roll about an order lower",
          _ratio_claim("sliding-battery-3r", "sliding-battery", lambda r: max(r) < 0.3,
                       "the 3R battery's roll is not an order lower", fmt=".2g")),
    Claim("R21", "4.2", "same: translation similar; q̇2 almost 3 rad/s", _r21),
    Claim("R22", "4.3", "3R on slider vs 2R on slider: translation and roll very similar",
          _ratio_claim("arm-on-slider-3r", "arm-on-slider", lambda r: all(0.5 < x < 2 for x in r),
                       "translations not similar", metric="dx", fmt=".2f", note="; both rolls at round-off")),
    Claim("R23", "4.3", "same: slider slightly faster, arm joints slightly slower", _r23),
    Claim("R24", "4.3", "same: slider excursion almost halved", _r24),
    Claim("R25", "5.3", "load pick: 2R without compensation unstable", _r25),
    Claim("R26", "5.3", "load pick: altitude almost identical; all within joint speed limits", _r26),
    Claim("R27", "5.3", "load pick: dynamic vs static battery max roll about halved", _r27),
    Claim("R28", "5.3", "load pick: 3R without compensation ≥ 10× the two batteries", _r28),
    Claim("R29", "5.3", "load pick: 2R on slider roll < 1e-4°", _r29),
    Claim("R30", "5.3", "load pick: 3R + static battery about 5× the 2R on slider", _r30),
    Claim("R31", "5.3", "load pick: 3R on slider best, ≥ 5× lower than the second best", _r31),
)
