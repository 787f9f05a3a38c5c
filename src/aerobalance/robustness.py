"""Robustness: every configuration under every condition over many seeds, on the sweep engine
(docs/robustness.md).

A *condition* is an overlay of scenario tables (still air; Dryden turbulence of a given
intensity, seeded; optionally position hold and the realistic rotor/sensor profile) and a
*seed* draws its random inputs: the turbulence and, with ``uncertainty``, the model's
parameters (every mass ±10 % uniform, every centre of mass shifted by up to ±5 mm along its
body's axis, every link length ±2 %, and with the realistic profile the gyro's start-up bias
±0.01 rad/s). The draws depend on the seed and the body's name only, so configurations that
share a body (the UAV, the arm's links) share its draws: the comparison is on common random
numbers. Each (configuration, condition) is one zip sweep (:func:`aerobalance.sweep.run_sweep`),
so the study runs on local processes or Ray and resumes after an interruption; its statistics
(:func:`statistics`) and ranking (:func:`ranking`) are computed from the sweeps' records and do
not depend on the executor or the worker count.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .model.presets import merged
from .sweep.spec import Parameter, SweepSpec

WIND_CONDITIONS = ("still", "light", "moderate", "severe")
MASS_SPREAD = 0.10  # relative, uniform (the issue's ±10 %)
COM_SPREAD = 0.005  # m along the body's x axis, uniform (off the axis a pendulum's law refuses its bob)
LENGTH_SPREAD = 0.02  # relative, uniform
GYRO_BIAS_SPREAD = 0.01  # rad/s, uniform: a MEMS gyro's start-up bias, about 0.6 °/s (ASSUMPTION, docs/assumptions.md)
METRICS = ("max_abs_roll_deg", "ee_rms_error", "ee_max_error", "max_abs_dx", "max_abs_dy", "termination")
# summary keys the rotor and actuator effects report, collected where the base scenario has them
OPTIONAL_METRICS = ("rotor_saturated_time", "actuator_violations")
EE_ERROR_STOP = 0.01  # m, as the picking presets' (docs/payload.md)
BOOTSTRAP = 2000
SHARE_WEIGHT = 1e9  # deg: a lower completed share outranks any median max |roll|
CI = 0.95


@dataclass(frozen=True)
class Condition:
    """One column of the study: the wind and the effects switched on."""

    wind: str = "still"
    position_hold: bool = False
    realistic: bool = False

    @property
    def name(self) -> str:
        extras = ["position-hold"] * self.position_hold + ["realistic"] * self.realistic
        return "+".join([self.wind, *extras])

    @property
    def random(self) -> bool:
        return self.wind != "still" or self.realistic

    def overlay(self) -> dict:
        """The scenario tables this condition adds (docs/wind.md, docs/rotors-and-sensing.md), and
        an end-effector error stop of :data:`EE_ERROR_STOP`: a run whose end-effector leaves its
        path by that much has failed its task (wind can carry the UAV beyond the arm's reach)."""
        d: dict = {"stops": {"ee_error": EE_ERROR_STOP}}
        if self.wind != "still":
            d["wind"] = {"model": "dryden", "intensity": self.wind, "seed": 0}
        if self.position_hold:
            d["controller"] = {"position": {}}
        if self.realistic:
            d["realistic"] = "s1000"
        return d


def _unit(seed: int, *key: str) -> float:
    """A uniform number in [−1, 1) from the seed and a name: the same body gets the same draw in
    every configuration."""
    entropy = list(f"{seed}|{'|'.join(key)}".encode())  # a SeedSequence of the seed and the names
    return np.random.default_rng(entropy).uniform(-1.0, 1.0)


def uncertain_values(base_dict: dict, seed: int) -> dict:
    """{path: value} of one seed's parameter draws for a scenario dict (the module docstring)."""
    model = base_dict["model"]
    values: dict = {"model.base.mass": model["base"]["mass"] * (1 + MASS_SPREAD * _unit(seed, "uav", "mass"))}
    for name, body in model["bodies"].items():
        if body["mass"] > 0:
            values[f"model.bodies.{name}.mass"] = body["mass"] * (1 + MASS_SPREAD * _unit(seed, name, "mass"))
            values[f"model.bodies.{name}.com[0]"] = body["com"][0] + COM_SPREAD * _unit(seed, name, "com")
        if body["parent"] != model["base"]["name"]:  # a link's length is its joint's distance from the parent joint
            scale = 1 + LENGTH_SPREAD * _unit(seed, body["parent"], "length")
            for axis in (0, 1):
                values[f"model.bodies.{name}.joint.origin[{axis}]"] = body["joint"]["origin"][axis] * scale
    for name, point in model.get("points", {}).items():
        scale = 1 + LENGTH_SPREAD * _unit(seed, point["body"], "length")
        for axis in (0, 1):
            values[f"model.points.{name}.position[{axis}]"] = point["position"][axis] * scale
    return values


def group_spec(config: str, condition: Condition, seeds: int, uncertainty: bool, duration: float) -> SweepSpec:
    """The zip sweep of one configuration under one condition: one run per seed (one run in all
    when nothing is random)."""
    from .presets import preset
    from .scenario import scenario_from_dict
    from .sweep.spec import summary_keys

    base_dict = merged(copy.deepcopy(preset(config, duration=duration).to_dict()), condition.overlay())
    base = scenario_from_dict(base_dict)
    base_dict = base.to_dict()
    count = seeds if (condition.random or uncertainty) else 1
    columns: dict[str, list] = {}
    for seed in range(count):
        values = uncertain_values(base_dict, seed) if uncertainty else {}
        if condition.wind != "still":
            values["wind.seed"] = seed
        if condition.realistic:
            values["sensors.seed"] = seed
            if uncertainty:
                values["sensors.gyro_bias"] = GYRO_BIAS_SPREAD * _unit(seed, "gyro", "bias")
        for path, value in values.items():
            columns.setdefault(path, []).append(value)
    known = summary_keys(base)
    metrics = METRICS + tuple(m for m in OPTIONAL_METRICS if m in known)
    return SweepSpec(
        name=f"{config.replace('/', '_')}__{condition.name}",
        base=base,
        base_dict=base_dict,
        parameters=tuple(Parameter(p, tuple(v)) for p, v in columns.items()),
        mode="zip" if columns else "grid",
        metrics=metrics,
    )


@dataclass
class GroupRuns:
    """The recorded runs of one configuration under one condition."""

    config: str
    condition: str
    table: dict[str, list]


def run_study(
    configs: list[str],
    conditions: list[Condition],
    seeds: int,
    out_dir,
    uncertainty: bool = False,
    duration: float = 19.0,
    executor: str = "local",
    workers: int | None = None,
    progress: bool = True,
) -> list[GroupRuns]:
    """Every configuration × condition × seed: each group a resumable sweep under ``out_dir/runs``,
    all of them run in one pass of the executor."""
    from .sweep.run import run_sweeps

    keys = [(config, condition) for config in configs for condition in conditions]
    specs = [group_spec(config, condition, seeds, uncertainty, duration) for config, condition in keys]
    outcomes = run_sweeps(
        [(spec, Path(out_dir) / "runs" / spec.name) for spec in specs],
        executor,
        workers,
        progress=progress,
        plots=False,
        desc="robustness",
    )
    return [GroupRuns(config, condition.name, o.table) for (config, condition), o in zip(keys, outcomes)]


def _percentile(values, q: float) -> float:
    return float(np.percentile(values, q)) if len(values) else float("nan")


def statistics(groups: list[GroupRuns]) -> list[dict]:
    """Per configuration and condition: runs, completed share, median and 95th percentile of the
    max |roll| (over completed runs), median RMS and 95th percentile max EE error, median and 95th
    percentile of the UAV's max |Δx| and |Δy|, and the shares with rotor saturation and actuator
    violations (where the effects report them)."""
    rows = []
    for g in groups:
        t = g.table
        done = [i for i, term in enumerate(t["termination"]) if term == "completed"]

        def col(name, done=done, t=t):
            return np.array([t[name][i] for i in done], float) if name in t else np.array([])

        row = {
            "configuration": g.config,
            "condition": g.condition,
            "runs": len(t["termination"]),
            "completed_share": len(done) / max(1, len(t["termination"])),
            "roll_median_deg": _percentile(col("max_abs_roll_deg"), 50),
            "roll_p95_deg": _percentile(col("max_abs_roll_deg"), 95),
            "ee_rms_median_mm": 1e3 * _percentile(col("ee_rms_error"), 50),
            "ee_max_p95_mm": 1e3 * _percentile(col("ee_max_error"), 95),
            "dx_median_mm": 1e3 * _percentile(col("max_abs_dx"), 50),
            "dx_p95_mm": 1e3 * _percentile(col("max_abs_dx"), 95),
            "dy_p95_mm": 1e3 * _percentile(col("max_abs_dy"), 95),
        }
        for name in OPTIONAL_METRICS:
            if name in t:
                row[f"{name}_share"] = float(np.mean([bool(v) for v in t[name]]))
        rows.append(row)
    return rows


def ranking(groups: list[GroupRuns], seed: int = 0) -> list[dict]:
    """Per condition, the configurations by median max |roll| (lowest first), with a bootstrap
    interval of the median and of the rank (percentile bootstrap over each group's runs,
    :data:`BOOTSTRAP` resamples, :data:`CI`; Efron & Tibshirani 1993, ch. 13). Configurations rank
    first by their completed share (a balancer that keeps more runs alive is better, whatever its
    roll), then by the median over their completed runs."""
    rng = np.random.default_rng(seed)
    lo_q, hi_q = 50 * (1 - CI), 50 * (1 + CI)
    rows = []
    for condition in dict.fromkeys(g.condition for g in groups):
        members = [g for g in groups if g.condition == condition]
        samples, shares = [], []
        for g in members:
            t = g.table
            rolls = np.array(
                [r for r, term in zip(t["max_abs_roll_deg"], t["termination"]) if term == "completed"], float
            )
            shares.append(len(rolls) / max(1, len(t["termination"])))
            if len(rolls) == 0:  # nothing completed: no median, ranked last
                samples.append((np.inf, np.full(BOOTSTRAP, np.inf)))
                continue
            picks = rng.integers(0, len(rolls), (BOOTSTRAP, len(rolls)))
            samples.append((np.median(rolls), np.median(rolls[picks], axis=1)))
        # completed share first (higher ranks first), then the median: in every resample too
        offset = (1.0 - np.array(shares))[:, None] * SHARE_WEIGHT
        boot = np.array([s[1] for s in samples]) + offset  # (configs, BOOTSTRAP)
        ranks = boot.argsort(axis=0, kind="stable").argsort(axis=0, kind="stable") + 1
        order = sorted(range(len(members)), key=lambda i: (-shares[i], samples[i][0]))
        for place, i in enumerate(order, 1):
            finite = np.isfinite(samples[i][1]).all()
            rows.append(
                {
                    "condition": condition,
                    "rank": place,
                    "configuration": members[i].config,
                    "roll_median_deg": float(samples[i][0]),
                    "median_ci_low": float(np.percentile(samples[i][1], lo_q)) if finite else math.nan,
                    "median_ci_high": float(np.percentile(samples[i][1], hi_q)) if finite else math.nan,
                    "rank_ci_low": int(np.percentile(ranks[i], lo_q, method="lower")),
                    "rank_ci_high": int(np.percentile(ranks[i], hi_q, method="higher")),
                    "completed_share": shares[i],
                }
            )
    return rows
