"""The study's reported comparisons R1–R31, evaluated on our runs: the one source of every claim.

Each :class:`Claim` is data: its id, the study's section and statement, the threshold we test
it against, and an evaluation, a function of a :class:`StudyRuns` cache and the threshold that
returns an :class:`Outcome` (the measured figures, the status and, for every "not", its reason,
written from the measured figures). The report (``aerobalance reproduce``), the generated
documentation (``aerobalance docs``) and the claim tests read this one table, so none of them
can disagree with another or carry a threshold of its own.

A claim that cannot be evaluated says so as its status (``not applicable``) with the reason,
e.g. a study the quick report skips.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from itertools import pairwise
from typing import Any

REPRODUCED, NOT_REPRODUCED, NOT_APPLICABLE = "reproduced", "not reproduced", "not applicable"
STATUSES = (REPRODUCED, NOT_REPRODUCED, NOT_APPLICABLE)

PERIODS = (19.0, 10.0)  # the study's two figure-eight periods, s
# deg: a roll this small is round-off of the discrete scheme (states of order 0.1–1 carry ~1e-16
# per step over ~2e4 steps), so ratios between two such rolls are numerical noise
ROUND_OFF_DEG = 1e-10


def _simulate_summary(name: str, period: float | None, scheme: str | None = None) -> dict:
    from .presets import preset
    from .simulate import simulate

    changes = {"scheme": scheme} if scheme else {}
    return simulate(preset(name, **changes) if period is None else preset(name, duration=period, **changes)).summary


@dataclass
class StudyRuns:
    """Runs by (preset, figure-eight period), simulated once and cached (summaries only).

    ``runner(name, period)`` returns a run's summary (``period`` None: the preset's own
    trajectory, e.g. the picking presets); the tests pass their session-wide run cache.
    ``extra`` holds the other studies: ``'rs'`` (rows of :func:`aerobalance.studies.rs_study`),
    ``'workspace'`` (scans by (preset, speed)) and ``'pick'`` (summaries by configuration).
    """

    summaries: dict = field(default_factory=dict)
    extra: dict = field(default_factory=dict)
    runner: Callable[[str, float | None], dict] = _simulate_summary
    scheme: str | None = None  # every run and study under this time-stepping scheme (None: the default)

    def __post_init__(self) -> None:
        if self.scheme and self.runner is _simulate_summary:
            self.runner = partial(_simulate_summary, scheme=self.scheme)

    def under(self, scheme: str) -> StudyRuns:
        """The same runs and studies under another scheme (built once, kept in ``extra``): the claims
        evaluated on both say where the schemes disagree (:func:`scheme_disagreements`)."""
        other = self.extra.setdefault("schemes", {})
        if scheme not in other:
            other[scheme] = StudyRuns(scheme=scheme)
        return other[scheme]

    def summary(self, name: str, period: float | None = 19.0) -> dict:
        key = (name, period)
        if key not in self.summaries:
            self.summaries[key] = self.runner(name, period)
        return self.summaries[key]

    def roll(self, name: str, period: float = 19.0) -> float:
        return self.summary(name, period)["max_abs_roll_deg"]

    def dx(self, name: str, period: float = 19.0) -> float:
        return self.summary(name, period)["max_abs_dx"]

    def run_studies(self, directions: int = 60) -> StudyRuns:
        """Fill the studies ``extra`` lacks: the r_s study (19 s), the workspace pair at both
        speeds (``directions`` lines each) and the picking runs. Returns self."""
        if "rs" not in self.extra:
            from .studies import rs_study

            self.extra["rs"] = rs_study(duration=19.0, scheme=self.scheme)
        if "workspace" not in self.extra:
            from .presets import preset
            from .workspace import scan

            changes = {"scheme": self.scheme} if self.scheme else {}
            self.extra["workspace"] = {
                (name, speed): scan(preset(name, **changes), directions=directions, speed=speed, progress=False)
                for name in ("arm-on-slider", "dynamic-sliding-battery")
                for speed in ("slow", "fast")
            }
        if "pick" not in self.extra:
            from .payload import PICK_CONFIGS, pick_name

            self.extra["pick"] = {c: self.summary(pick_name(c), None) for c in PICK_CONFIGS}
        return self


@dataclass(frozen=True)
class Outcome:
    """A claim evaluated: the measured figures (text), the status, and why where it is not reproduced."""

    measured: str
    status: str
    reason: str = ""


@dataclass(frozen=True)
class Claim:
    """One comparison of the study: ``statement`` may name ``threshold``'s keys (``{at_19:g}``)."""

    id: str
    section: str
    statement: str
    threshold: dict[str, Any]
    evaluate_with: Callable[[StudyRuns, dict[str, Any]], Outcome]

    @property
    def text(self) -> str:
        return self.statement.format(**self.threshold)

    def evaluate(self, runs: StudyRuns) -> Outcome:
        """The outcome on ``runs``; a study the runs lack makes the claim not applicable."""
        try:
            return self.evaluate_with(runs, self.threshold)
        except KeyError as exc:
            return Outcome("—", NOT_APPLICABLE, f"needs a study these runs skipped ({exc})")


def _verdict(measured: str, ok: bool, reason_if_not: str) -> Outcome:
    return Outcome(measured, REPRODUCED) if ok else Outcome(measured, NOT_REPRODUCED, reason_if_not)


_METRICS = {"roll": ("max |roll|", StudyRuns.roll), "dx": ("max |Δx|", StudyRuns.dx)}


def _ratios(runs, num, den, metric="roll") -> list[float]:
    """[ratio at 19 s, ratio at 10 s] of a metric ('roll' or 'dx'), num over den."""
    get = _METRICS[metric][1]
    return [get(runs, num, p) / max(get(runs, den, p), 1e-300) for p in PERIODS]


def deg(value: float, fmt: str = ".3g") -> str:
    """A roll in degrees; below :data:`ROUND_OFF_DEG` its digits are noise, so it reads "round-off"."""
    return f"round-off (< {ROUND_OFF_DEG:g}°)" if value < ROUND_OFF_DEG else f"{value:{fmt}}°"


def _ratio_text(runs, num, den, r, metric="roll", fmt=".3g") -> str:
    """The ratios at both periods; a roll ratio with a side at round-off shows the two rolls instead."""
    what, get = _METRICS[metric]
    parts = []
    for p, x in zip(PERIODS, r):
        a, b = get(runs, num, p), get(runs, den, p)
        noise = metric == "roll" and min(a, b) < ROUND_OFF_DEG
        parts.append(f"{deg(a)} / {deg(b)} ({p:g} s)" if noise else f"{x:{fmt}}× ({p:g} s)")
    return f"{what} {num} / {den}: " + ", ".join(parts)


def _both(r, fmt=".3g") -> str:
    return f"{r[0]:{fmt}}× (19 s) and {r[1]:{fmt}}× (10 s)"


def _ratio_claim(num, den, holds, reason, metric="roll", fmt=".3g"):
    """An evaluation of the ratios r = [19 s, 10 s] of num/den: ``holds(r, threshold)`` decides,
    ``reason(r, threshold)`` writes the "not" from the figures."""

    def evaluate(runs, t):
        r = _ratios(runs, num, den, metric)
        return _verdict(_ratio_text(runs, num, den, r, metric, fmt), holds(r, t), reason(r, t))

    return evaluate


def _at_least(r, t) -> bool:
    """The ratios reach the study's factors ``at_19``/``at_10`` (absent: 1, any improvement)."""
    return r[0] >= t.get("at_19", 1.0) and r[1] >= t.get("at_10", 1.0)


def _within(r, t) -> bool:
    return all(t["low"] < x < t["high"] for x in r)


def _below(r, t) -> bool:
    return max(r) < t["below"]


def _short_of(what):
    """A reason for ratios that miss the study's factors, with ``what`` explaining why."""
    return lambda r, t: f"ours {_both(r)}, against the study's {_study_factors(t)}; {what}"


def _study_factors(t) -> str:
    parts = [f"{t[k]:g}× at {k[3:]} s" for k in ("at_19", "at_10") if k in t]
    return " and ".join(parts) or f"{t.get('low', '')}–{t.get('high', '')}×"


CH23 = (
    "initial-2r",
    "sliding-battery",
    "pendulum",
    "dual-arm-x",
    "dual-arm-xy",
    "reaction-wheel",
    "arm-on-slider",
    "dynamic-sliding-battery",
)


# --- chapters 2 and 3 ----------------------------------------------------------------------------


def _r4(runs, t):
    rows = sorted(runs.extra["rs"], key=lambda r: -r["r_s_m"])
    rolls = [r["max_roll_deg"] for r in rows]
    rises = [
        f"{a['r_s_m']:+.2f} → {b['r_s_m']:+.2f} m" for a, b in pairwise(rows) if b["max_roll_deg"] >= a["max_roll_deg"]
    ]
    return _verdict(
        ", ".join(f"{r['r_s_m']:+.2f} m: {r['max_roll_deg']:.3g}°" for r in rows),
        all(a > b for a, b in pairwise(rolls)),
        f"the roll does not fall from {', '.join(rises)} (19 s)",
    )


def _r8(runs, t):
    s_xy, s_x = runs.summary("dual-arm-xy", 19.0), runs.summary("dual-arm-x", 19.0)
    dy = s_xy["max_abs_dy"] / s_x["max_abs_dy"]
    roll = s_xy["max_abs_roll_deg"] / s_x["max_abs_roll_deg"]
    return _verdict(
        f"19 s: |Δy| xy/x {dy:.2g}×, roll xy/x {roll:.3g}×",
        dy < t["dy_below"] and roll > 1,
        f"|Δy| xy/x is {dy:.2g}× (cancelled: below {t['dy_below']:g}×) and roll xy/x {roll:.3g}× (higher: above 1×)",
    )


def _r9(runs, t):
    r = _ratios(runs, "pendulum", "reaction-wheel")
    s = runs.summary("reaction-wheel", 10.0)
    measured = (
        f"{_ratio_text(runs, 'pendulum', 'reaction-wheel', r)}; wheel (10 s) {s['wheel_max_speed']:.0f} rad/s, "
        f"{s['wheel_max_acceleration']:.0f} rad/s²"
    )
    return _verdict(measured, _at_least(r, t), _short_of("the ratio depends on the assumed wheel inertia")(r, t))


def _r10(runs, t):
    lowest = [min(CH23, key=lambda n: runs.roll(n, p)) for p in PERIODS]
    s = runs.summary("arm-on-slider", 10.0)
    over = s["joints_over_speed_limit"] + s["joints_over_position_limit"]
    return _verdict(
        f"lowest roll: {lowest[0]} (19 s), {lowest[1]} (10 s); arm-on-slider {deg(s['max_abs_roll_deg'])} "
        f"at 10 s, over limits: {over or 'none'}",
        all(w == "arm-on-slider" for w in lowest) and not over,
        f"lowest roll: {lowest[0]} (19 s), {lowest[1]} (10 s); joints over limits: {over or 'none'}",
    )


def _r11(runs, t):
    r = _ratios(runs, "dynamic-sliding-battery", "arm-on-slider")
    floor = max(runs.roll("arm-on-slider", p) for p in PERIODS) < ROUND_OFF_DEG
    note = "; arm-on-slider's roll is round-off, so the ratio only bounds the order from below" if floor else ""
    return _verdict(
        _ratio_text(runs, "dynamic-sliding-battery", "arm-on-slider", r, fmt=".2g") + note,
        _at_least(r, t),
        _short_of("below two orders of magnitude")(r, t),
    )


def _r13(runs, t):
    a, b = runs.summary("arm-on-slider", 10.0), runs.summary("dynamic-sliding-battery", 10.0)
    rev = [b["max_joint_speed"][j] / a["max_joint_speed"][j] for j in ("q1", "q2")]
    pri = b["max_joint_speed"]["qc"] / a["max_joint_speed"]["qc"]
    similar = all(t["similar_low"] < r < t["similar_high"] for r in rev)
    return _verdict(
        f"10 s: q̇1 {rev[0]:.2f}×, q̇2 {rev[1]:.2f}×, q̇c {pri:.2f}× (dynamic / arm-on-slider)",
        similar and pri > t["prismatic_above"],
        (
            f"the slider is {pri:.2f}× as fast, not more than {t['prismatic_above']:g}×: our dynamic "
            "battery vibrates too little (docs/claims-chapters-2-3.md)"
        )
        if similar
        else f"revolute speeds {rev[0]:.2f}× and {rev[1]:.2f}× are not similar",
    )


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "R1",
        "2.2",
        "static sliding battery vs no balancing, 19 s: max roll ≥ {at_19:g}× lower",
        dict(at_19=40.0),
        _ratio_claim("initial-2r", "sliding-battery", _at_least, _short_of("lower, not enough")),
    ),
    Claim(
        "R2",
        "2.2",
        "same, 10 s: max roll ≥ {at_10:g}× lower",
        dict(at_10=27.0),
        _ratio_claim("initial-2r", "sliding-battery", _at_least, _short_of("lower, not enough")),
    ),
    Claim(
        "R3",
        "2.2",
        "static sliding battery: the UAV stays at its initial x (drift ≤ 1/{at_19:g} of the unbalanced)",
        dict(at_19=10.0, at_10=10.0),
        _ratio_claim(
            "initial-2r",
            "sliding-battery",
            _at_least,
            lambda r, t: f"the UAV drifts {1 / min(r):.0%} of the unbalanced drift",
            metric="dx",
        ),
    ),
    Claim("R4", "2.2", "roll falls monotonically as r_s decreases", {}, _r4),
    Claim(
        "R5",
        "2.3",
        "pendulum vs sliding battery: max roll ≥ {at_19:g}× (19 s), ≥ {at_10:g}× (10 s) lower",
        dict(at_19=1.8, at_10=1.9),
        _ratio_claim(
            "sliding-battery",
            "pendulum",
            _at_least,
            _short_of("the ratio depends on the assumed pendulum length (docs/claims-chapters-2-3.md)"),
        ),
    ),
    Claim(
        "R6",
        "2.3",
        "pendulum vs sliding battery: UAV x displacement about 2× lower ({low:g}–{high:g}×)",
        dict(low=1.5, high=3.0),
        _ratio_claim(
            "sliding-battery",
            "pendulum",
            _within,
            lambda r, t: (
                f"lower, but {_both(r, '.2g')}, not about 2×: the drift follows the mean roll, "
                "not its peak (docs/claims-chapters-2-3.md)"
            ),
            metric="dx",
        ),
    ),
    Claim(
        "R7",
        "2.4",
        "dual arm (v_y = 0): roll and displacement worse than the earlier methods, especially the "
        "pendulum (roll ratio > {at_19:g}×)",
        dict(at_19=1.0, at_10=1.0),
        _ratio_claim(
            "dual-arm-x",
            "pendulum",
            lambda r, t: min(r) > t["at_19"],
            lambda r, t: (
                f"ours {_both(r, '.2f')}: the counterweight arm's start height, which the study "
                "does not give, decides the order (docs/claims-chapters-2-3.md)"
            ),
        ),
    ),
    Claim(
        "R8",
        "2.4",
        "dual arm, y-momentum variant: y translation almost cancelled (≤ {dy_below:g}×), roll higher",
        dict(dy_below=0.05),
        _r8,
    ),
    Claim(
        "R9",
        "3.1",
        "reaction wheel vs pendulum: max roll ≥ {at_19:g}× (19 s), ≥ {at_10:g}× (10 s) lower; wheel speed infeasible",
        dict(at_19=5.0, at_10=6.6),
        _r9,
    ),
    Claim("R10", "3.2", "arm on sliding battery: lowest roll of all chapter 2–3 methods; joints feasible", {}, _r10),
    Claim(
        "R11",
        "3.3",
        "dynamic sliding battery vs arm-on-slider: roll about two orders of magnitude higher (≥ {at_19:g}×)",
        dict(at_19=100.0, at_10=100.0),
        _r11,
    ),
    Claim(
        "R12",
        "3.3",
        "dynamic sliding battery vs arm-on-slider: displacement slightly smaller (< {below:g}×)",
        dict(below=1.0),
        _ratio_claim(
            "dynamic-sliding-battery",
            "arm-on-slider",
            _below,
            lambda r, t: (
                f"ours {_both(r, '.2f')}: the dynamic battery's residual roll adds a drift of "
                "the system CoG that arm-on-slider does not have (docs/claims-chapters-2-3.md)"
            ),
            metric="dx",
        ),
    ),
    Claim(
        "R13",
        "3.3",
        "dynamic vs arm-on-slider: revolute speeds similar ({similar_low:g}–{similar_high:g}×), "
        "prismatic more than double",
        dict(similar_low=0.5, similar_high=2.0, prismatic_above=2.0),
        _r13,
    ),
)


# --- §3.4 workspace ----------------------------------------------------------------------------


def _r14(runs, t):
    causes = set()
    for scan in runs.extra["workspace"].values():
        causes |= {line.cause for line in scan.lines}
    limits = {"joint-limit", "velocity-limit"}
    others = sorted(causes - limits - {"uav-translation"})
    return _verdict(
        f"stop causes: {', '.join(sorted(causes))}",
        not others and bool(causes & limits),
        f"runs also stop by {', '.join(others) or 'no limit'}; the EE-error and singular stops are "
        "ours, beyond the study",
    )


def _r15(runs, t):
    scans = runs.extra["workspace"]
    parts, ok = [], True
    for speed in ("slow", "fast"):
        a, d = scans[("arm-on-slider", speed)], scans[("dynamic-sliding-battery", speed)]
        up = d.sector_area(0, 180) / a.sector_area(0, 180)
        low = d.sector_area(180, 360) / a.sector_area(180, 360)
        parts.append(f"{speed}: area {d.area / a.area:.2f}×, upper {up:.2f}×, lower {low:.2f}×")
        ok &= d.area > a.area and up > low and abs(low - 1) < t["lower_within"]
    text = "dynamic-sliding-battery / arm-on-slider " + "; ".join(parts)
    return _verdict(text, ok, f"the decoupled battery's workspace is not larger upward ({'; '.join(parts)})")


# --- chapter 4: redundant arms -----------------------------------------------------------------


def _speed(s, joint):
    return s["max_joint_speed"][joint]


def _ended(s) -> str:
    return f"{s['termination']} at {s['simulated_time']:.2f} s"


def _r18(runs, t):
    s = runs.summary("initial-3r", 10.0)
    v = _speed(s, "q2")
    completed = s["termination"] == "completed"
    reason = (
        f"the peak joint-2 speed is {v:.2f} rad/s"
        if completed
        else f"our 10 s 3R run ends {_ended(s)}: the zero-torque row drifts the arm into a singular "
        f"configuration, where the joint speeds blow up (docs/redundant.md)"
    )
    return _verdict(f"peak q̇2 {v:.2f} rad/s (10 s, {_ended(s)})", completed and t["low"] < v < t["high"], reason)


def _r19(runs, t):
    a, b = runs.summary("initial-3r", 19.0), runs.summary("initial-3r-dls", 19.0)
    speed = max(b["max_joint_speed"].values()) / max(a["max_joint_speed"].values())
    roll = b["max_abs_roll_deg"] / a["max_abs_roll_deg"]
    return _verdict(
        f"19 s, DLS / exact: joint speed {speed:.2f}×, roll {roll:.2f}×",
        speed < 1 and roll > 1,
        f"DLS gives {speed:.2f}× the joint speed and {roll:.2f}× the roll",
    )


def _r21(runs, t):
    s = runs.summary("sliding-battery-3r", 10.0)
    dx = runs.dx("sliding-battery-3r", 19.0) / runs.dx("sliding-battery", 19.0)
    return _verdict(
        f"max |Δx| 3R/2R {dx:.3g}× (19 s); peak q̇2 {_speed(s, 'q2'):.2f} rad/s (10 s)",
        t["low"] < dx < t["high"],
        f"ours translates {dx:.2g}× the 2R's: with zero roll the thrust never tilts",
    )


def _r22(runs, t):
    r = _ratios(runs, "arm-on-slider-3r", "arm-on-slider", "dx")
    rolls = [runs.roll(n, p) for n in ("arm-on-slider-3r", "arm-on-slider") for p in PERIODS]
    return _verdict(
        _ratio_text(runs, "arm-on-slider-3r", "arm-on-slider", r, "dx", ".2f")
        + f"; max |roll| {deg(max(rolls))} at most",
        _within(r, t) and max(rolls) < ROUND_OFF_DEG,
        f"dx ratios {_both(r, '.2f')}, rolls up to {deg(max(rolls))}",
    )


def _r23(runs, t):
    a, b = runs.summary("arm-on-slider", 10.0), runs.summary("arm-on-slider-3r", 10.0)
    slider = _speed(b, "qc") / _speed(a, "qc")
    arm = [_speed(b, j) / _speed(a, j) for j in ("q1", "q2")]
    return _verdict(
        f"10 s, 3R / 2R: q̇c {slider:.2f}×, arm joints {arm[0]:.2f}×, {arm[1]:.2f}×",
        slider > 1 and max(arm) < 1,
        f"the minimum-norm 3R solution moves the slider {slider:.2f}× as fast, not faster",
    )


def _r24(runs, t):
    a, b = runs.summary("arm-on-slider", 19.0), runs.summary("arm-on-slider-3r", 19.0)

    def span(s, j):
        return s["joint_range"][j][1] - s["joint_range"][j][0]

    r = span(b, "qc") / span(a, "qc")
    return _verdict(
        f"19 s: slider excursion 3R / 2R {r:.2f}×",
        r < t["below"],
        f"the slider excursion is {r:.2f}× the 2R's, not almost halved (< {t['below']:g}×)",
    )


# --- chapter 5: payload picking ------------------------------------------------------------------


def _pick(runs, config):
    return runs.extra["pick"][config]


def _r25(runs, t):
    s = _pick(runs, "initial-2r")
    return _verdict(
        f"pick/initial-2r: {s['termination']}, max |roll| {s['max_abs_roll_deg']:.3g}°",
        s["termination"] != "completed",
        f"ours completes with a max |roll| of {s['max_abs_roll_deg']:.3g}°: both PID loops are stable "
        "and the payload moment is bounded (docs/payload.md)",
    )


def _r26(runs, t):
    done = {k: v for k, v in runs.extra["pick"].items() if v["termination"] == "completed"}
    dy = [v["max_abs_dy"] for v in done.values()]
    fast = [k for k, v in done.items() if v["joints_over_speed_limit"]]
    spread = max(dy) / min(dy)
    return _verdict(
        f"altitude loss {min(dy) * 1e3:.1f}–{max(dy) * 1e3:.1f} mm over {len(done)} completed runs; "
        f"over speed limits: {fast or 'none'}",
        spread < t["spread_below"] and not fast,
        f"the altitude losses differ by {spread:.2f}×, or {fast} exceed their speed limits",
    )


def _r27(runs, t):
    d, s = _pick(runs, "dynamic-sliding-battery"), _pick(runs, "sliding-battery")
    r_max, r_min = d["max_roll"] / s["max_roll"], d["min_roll"] / s["min_roll"]
    return _verdict(
        f"dynamic / static battery: max roll {r_max:.2f}×, min roll {r_min:.2f}×",
        t["max_low"] < r_max < t["max_high"] and t["min_low"] < r_min < t["min_high"],
        f"the max roll falls to {r_max:.2f}×, not about half; the min roll is {r_min:.2f}×",
    )


def _r28(runs, t):
    roll = _pick(runs, "initial-3r")["max_abs_roll_deg"]
    r = {c: roll / _pick(runs, c)["max_abs_roll_deg"] for c in ("dynamic-sliding-battery", "sliding-battery")}
    short = [f"{v:.3g}× the {c}" for c, v in r.items() if v < t["at_least"]]
    return _verdict(
        f"initial-3r / dynamic battery {r['dynamic-sliding-battery']:.3g}×, "
        f"/ static battery {r['sliding-battery']:.3g}×",
        not short,
        f"{' and '.join(short)}, under the study's {t['at_least']:g}×",
    )


def _r29(runs, t):
    s = _pick(runs, "arm-on-slider")
    return _verdict(
        f"pick/arm-on-slider max |roll| {deg(s['max_abs_roll_deg'])}",
        s["max_abs_roll_deg"] < t["below_deg"] and s["termination"] == "completed",
        f"pick/arm-on-slider {s['termination']}, max |roll| {deg(s['max_abs_roll_deg'])}",
    )


def _r30(runs, t):
    s, ref = _pick(runs, "sliding-battery-3r"), _pick(runs, "arm-on-slider")
    roll, ref_roll = s["max_abs_roll_deg"], ref["max_abs_roll_deg"]
    measured = f"pick/sliding-battery-3r {deg(roll)} ({_ended(s)}), pick/arm-on-slider {deg(ref_roll)}" + (
        f": {roll / ref_roll:.3g}×" if min(roll, ref_roll) >= ROUND_OFF_DEG else ""
    )
    if s["termination"] != "completed":
        return Outcome(
            measured,
            NOT_REPRODUCED,
            f"pick/sliding-battery-3r ends {_ended(s)}: its zero-torque arm side must store part of "
            "the payload's angular impulse (docs/payload.md)",
        )
    ok = min(roll, ref_roll) >= ROUND_OFF_DEG and t["low"] < roll / ref_roll < t["high"]
    return _verdict(measured, ok, "the rolls are at round-off or their ratio is not about 5×")


def _r31(runs, t):
    best = _pick(runs, "arm-on-slider-3r")["max_abs_roll_deg"]
    other = _pick(runs, "arm-on-slider")["max_abs_roll_deg"]
    return _verdict(
        f"arm-on-slider-3r {deg(best)} vs arm-on-slider {deg(other)}",
        best * t["at_least"] <= other and other > ROUND_OFF_DEG,
        f"both rolls are below {ROUND_OFF_DEG:g}°, round-off of our discrete scheme (exact zero "
        "torque): their order is numerical noise",
    )


CLAIMS = CLAIMS + (
    Claim(
        "R14",
        "3.4",
        "workspace: only joint position and velocity limits stop a run; the workspace is asymmetric",
        {},
        _r14,
    ),
    Claim(
        "R15",
        "3.4",
        "decoupled dynamic battery: larger workspace than arm-on-slider, especially upward",
        dict(lower_within=0.15),
        _r15,
    ),
    Claim(
        "R16",
        "4.1",
        "3R vs 2R, no compensation: roll higher at 19 s, slightly lower at 10 s",
        {},
        _ratio_claim(
            "initial-3r",
            "initial-2r",
            lambda r, t: r[0] > 1 and r[1] < 1,
            lambda r, t: (
                f"our 3R rolls {_both(r, '.2f')} the 2R: lower at 19 s too; the 3R preset's "
                "row and start are assumptions of the redundant-arm study (docs/redundant.md)"
            ),
            fmt=".2f",
        ),
    ),
    Claim(
        "R17",
        "4.1",
        "3R vs 2R: translation better at both durations",
        dict(below=1.0),
        _ratio_claim(
            "initial-3r",
            "initial-2r",
            _below,
            lambda r, t: f"the 3R arm translates {_both(r, '.2f')} the 2R's",
            metric="dx",
            fmt=".2f",
        ),
    ),
    Claim(
        "R18", "4.1", "3R, 10 s: joint-2 speed reaches 3 rad/s ({low:g}–{high:g} rad/s)", dict(low=2.0, high=4.0), _r18
    ),
    Claim("R19", "4.1", "damped least squares lowers joint speeds but raises roll", {}, _r19),
    Claim(
        "R20",
        "4.2",
        "3R + static battery vs 2R + static battery: roll about an order lower (< {below:g}×)",
        dict(below=0.3),
        _ratio_claim(
            "sliding-battery-3r",
            "sliding-battery",
            _below,
            lambda r, t: f"the 3R battery rolls {_both(r, '.2g')} the 2R's",
            fmt=".2g",
        ),
    ),
    Claim(
        "R21", "4.2", "same: translation similar ({low:g}–{high:g}×); q̇2 almost 3 rad/s", dict(low=0.3, high=3.0), _r21
    ),
    Claim(
        "R22",
        "4.3",
        "3R on slider vs 2R on slider: translation ({low:g}–{high:g}×) and roll very similar",
        dict(low=0.5, high=2.0),
        _r22,
    ),
    Claim("R23", "4.3", "same: slider slightly faster, arm joints slightly slower", {}, _r23),
    Claim("R24", "4.3", "same: slider excursion almost halved (< {below:g}×)", dict(below=0.65), _r24),
    Claim("R25", "5.3", "load pick: 2R without compensation unstable", {}, _r25),
    Claim(
        "R26",
        "5.3",
        "load pick: altitude almost identical (spread < {spread_below:g}×); all within joint speed limits",
        dict(spread_below=1.1),
        _r26,
    ),
    Claim(
        "R27",
        "5.3",
        "load pick: dynamic vs static battery max roll about halved ({max_low:g}–{max_high:g}×), "
        "min roll alike ({min_low:g}–{min_high:g}×)",
        dict(max_low=0.3, max_high=0.7, min_low=0.7, min_high=1.4),
        _r27,
    ),
    Claim(
        "R28", "5.3", "load pick: 3R without compensation ≥ {at_least:g}× the two batteries", dict(at_least=10.0), _r28
    ),
    Claim("R29", "5.3", "load pick: 2R on slider roll < {below_deg:g}°", dict(below_deg=1e-4), _r29),
    Claim(
        "R30",
        "5.3",
        "load pick: 3R + static battery about 5× the 2R on slider ({low:g}–{high:g}×)",
        dict(low=2.0, high=20.0),
        _r30,
    ),
    Claim(
        "R31",
        "5.3",
        "load pick: 3R on slider best, ≥ {at_least:g}× lower than the second best",
        dict(at_least=5.0),
        _r31,
    ),
)

BY_ID = {claim.id: claim for claim in CLAIMS}


def evaluate_all(runs: StudyRuns) -> dict[str, Outcome]:
    """Every claim's outcome on ``runs``, by id, in the study's order."""
    return {claim.id: claim.evaluate(runs) for claim in CLAIMS}


def scheme_disagreements(runs: StudyRuns, scheme: str = "euler") -> list[tuple[Claim, Outcome, Outcome]]:
    """(claim, outcome on ``runs``, outcome under ``scheme``) of every claim whose status the two
    schemes give differently (the claims are evaluated under the default scheme; docs/claims.md)."""
    default, other = evaluate_all(runs), evaluate_all(runs.under(scheme).run_studies())
    return [(c, default[c.id], other[c.id]) for c in CLAIMS if default[c.id].status != other[c.id].status]


def counts(outcomes: dict[str, Outcome]) -> dict[str, int]:
    """How many outcomes have each status."""
    return {status: sum(o.status == status for o in outcomes.values()) for status in STATUSES}


def counts_sentence(outcomes: dict[str, Outcome]) -> str:
    c = counts(outcomes)
    return (
        f"{c[REPRODUCED]} reproduced, {c[NOT_REPRODUCED]} not reproduced, {c[NOT_APPLICABLE]} not applicable, "
        f"of {len(outcomes)} claims"
    )
