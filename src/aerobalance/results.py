"""Result: named time series, summary metrics, save/load (CSV, NPZ, MAT, JSON), provenance."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from ._version import __version__
from .layout import ROTORS
from .model import model_description
from .timeseries import check_formats
from .timeseries import read as load_timeseries  # the reader of what save writes
from .timeseries import write as write_timeseries

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .balancing import ReactionWheel
    from .effects import Actuator
    from .model.core import Model
    from .scenario import Scenario

DYNAMICS_METRICS = ("max_abs_reaction_moment", "max_abs_net_moment")  # need inverse dynamics


@dataclass
class Result:
    """One run: ``columns`` maps names to arrays (SI units, radians) on the time grid ``t``.

    Attributes
    ----------
    scenario : Scenario
        The fully resolved scenario that ran.
    q0 : ndarray
        The balanced start (x, y, φ, q_m…).
    columns : dict[str, ndarray]
        ``t, x, y, roll, <joint>…, <joint>_vel…, ee_x, ee_y, ee_x_des, ee_y_des, U1, U2``, then
        velocities, ``<joint>_acc``, ``tau_<joint>``, reaction wrench, momentum, and more.
    termination : str
        ``completed`` or the cause that ended the run (``singular``, ``crash``, …).
    """

    scenario: Scenario
    q0: np.ndarray
    columns: dict[str, np.ndarray]
    termination: str
    detail: str = ""
    condition: float = 1.0
    summary: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_log(
        cls,
        scenario: Scenario,
        q0: np.ndarray,
        data: np.ndarray,
        cause: str,
        detail_index: int,
        cond: float,
        dynamics: bool = True,
    ) -> Result:
        """The result of a kernel log (:func:`aerobalance.kernel.run_k`); ``dynamics=False``: the
        run skipped inverse dynamics, so its reaction and torque metrics are None."""
        from .kernel import column_stats_k

        index = log_index(scenario.model, scenario.effects)
        cols = {k: data[:, i] for k, i in index.items()}
        names = scenario.model.joint_names
        detail = names[detail_index] if 0 <= detail_index < len(names) else ""
        r = cls(scenario, np.asarray(q0), cols, cause, detail, float(cond))
        stats = np.zeros((4, data.shape[1]))
        column_stats_k(data, stats)
        r.summary = r.compute_summary(_ColumnStats(index, stats, len(data)), dynamics)
        return r

    @classmethod
    def load(cls, folder: str | Path) -> Result:
        """The run that :meth:`save` wrote to ``folder`` (its scenario, time series and summary);
        the start ``q0`` is the logged row 0."""
        from .outputs import RUN_MARKER
        from .scenario import load as load_scenario

        folder = Path(folder)
        if not (folder / RUN_MARKER).is_file():
            raise FileNotFoundError(f"{folder}: not a run folder (no {RUN_MARKER}; write one with aerobalance run)")
        series = next((f for f in (folder / f"timeseries.{x}" for x in ("npz", "csv", "parquet")) if f.is_file()), None)
        if series is None:
            raise FileNotFoundError(f"{folder}: no timeseries.npz, .csv or .parquet")
        summary = json.loads((folder / RUN_MARKER).read_text())
        columns = load_timeseries(series)
        r = cls(load_scenario(folder / "scenario.toml"), np.zeros(0), columns, summary["termination"])
        r.q0 = r.q()[0]
        r.detail = summary.get("termination_detail") or ""
        r.summary = summary
        return r

    # --- access ---------------------------------------------------------------------------------
    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    @property
    def t(self) -> np.ndarray:
        return self.columns["t"]

    @property
    def model(self) -> Model:
        return self.scenario.model

    def q(self) -> np.ndarray:
        """Configurations (N × (3+n)): x, y, φ, q_m."""
        m = self.model
        return np.column_stack([self["x"], self["y"], self["roll"]] + [self[j] for j in m.joint_names])

    def qd(self) -> np.ndarray:
        m = self.model
        return np.column_stack([self["vx"], self["vy"], self["omega"]] + [self[f"{j}_vel"] for j in m.joint_names])

    # --- metrics ----------------------------------------------------------------------------------
    def compute_summary(self, stats: _ColumnStats, dynamics: bool = True) -> dict[str, Any]:
        """The run's metrics from one pass of column statistics (``stats``)."""
        m = self.model
        steps = stats.rows
        ee_rms = math.sqrt(stats.sumsq("ee_error") / steps) if steps else 0.0
        s: dict[str, Any] = {
            "scenario": self.scenario.name,
            "termination": self.termination,
            "termination_detail": self.detail,
            "condition_at_stop": self.condition if self.termination == "singular" else None,
            "simulated_time": float(self.t[-1]) if steps else 0.0,
            "planned_time": self.scenario.run_duration,
            "steps": steps,
            "dt": self.scenario.dt,
            "max_abs_roll": stats.max_abs("roll"),
            "max_abs_roll_deg": math.degrees(stats.max_abs("roll")),
            "max_roll": stats.max("roll"),
            "min_roll": stats.min("roll"),
            "max_abs_dx": stats.max_abs("x", self.q0[0]),
            "max_abs_dy": stats.max_abs("y", self.q0[1]),
            "ee_rms_error": ee_rms,
            "ee_max_error": stats.max_abs("ee_error"),
            "max_abs_U2": stats.max_abs("U2"),
            "max_abs_reaction_moment": stats.max_abs("reaction_moment") if dynamics else None,
            # from step 1: step 0 has zero accelerations by convention, so a law lagged by one
            # step (the wheel, docs/design.md: lagged start values) shows the static moment there once
            "max_abs_net_moment": stats.peak_after_start("net_moment") if dynamics else None,
            "max_condition": stats.max_abs("cond"),
            "max_joint_speed": {j: stats.max_abs(f"{j}_vel") for j in m.joint_names},
            "max_joint_acceleration": {j: stats.max_abs(f"{j}_acc") for j in m.joint_names},
            "joint_range": {j: [stats.min(j), stats.max(j)] for j in m.joint_names},
        }
        over_speed, over_range = [], []
        for b in m.moving_bodies:
            j = b.joint.name
            if b.joint.velocity_limit and s["max_joint_speed"][j] > b.joint.velocity_limit:
                over_speed.append(j)
            lim = b.joint.position_limits
            if lim and (s["joint_range"][j][0] < lim[0] or s["joint_range"][j][1] > lim[1]):
                over_range.append(j)
        s["joints_over_speed_limit"] = over_speed
        s["joints_over_position_limit"] = over_range
        s["violations"] = self._violations(stats)
        completed = self.termination == "completed"
        s["status"] = "completed-with-violations" if completed and s["violations"] else self.termination
        if stats.max("saturated") > 0:  # a 0/1 flag per step: its sum of squares counts them
            s["saturated_steps"] = int(stats.sumsq("saturated"))
        for law in self.scenario.laws:
            if law.kind == "reaction-wheel":
                wheel = cast("ReactionWheel", law)
                speed = stats.max_abs(f"{wheel.joint}_vel")
                s["wheel_max_speed"] = speed
                s["wheel_max_acceleration"] = stats.max_abs(f"{wheel.joint}_acc")
                s["wheel_speed_limit"] = wheel.speed_limit
                s["wheel_speed_excess"] = max(0.0, speed - wheel.speed_limit)
        if self.scenario.payload is not None:
            after = self.t >= self.scenario.payload.grasp_time
            off = np.nonzero(after & (self["contact_force"] <= 0))[0]
            s["lift_off_time"] = float(self.t[off[0]]) if len(off) else None
        rotors = self.scenario.rotors
        if rotors is not None:  # issue 19
            s["rotor_saturated_time"] = stats.sumsq("rotor_saturated") * self.scenario.dt
            s["rotor_min_thrust_margin"] = min(
                min(rotors.thrust_max - stats.max(f"rotor_{i + 1}"), stats.min(f"rotor_{i + 1}") - rotors.thrust_min)
                for i in range(ROTORS)
            )
        if self.scenario.sensors is not None and steps:
            s["max_abs_roll_estimate_error"] = float(np.abs(self["roll_meas"] - self["roll"]).max())
            s["max_abs_position_error"] = float(np.hypot(self["x_meas"] - self["x"], self["y_meas"] - self["y"]).max())
        if self.scenario.actuators:
            s["actuator_limited_time"] = stats.sumsq("actuator_limited") * self.scenario.dt
            s["actuators"] = {a.joint: self._actuator_load(a, stats, dynamics) for a in self.scenario.actuators}
        s["version"] = __version__
        s["scenario_hash"] = self.scenario.hash()
        return s

    def _actuator_load(self, actuator: Actuator, stats: _ColumnStats, dynamics: bool) -> dict[str, Any]:
        """A joint actuator's force or torque over the run (the inverse dynamics of the delivered
        motion, from step 1): peak, RMS, margin to its limit and the steps beyond it."""
        if not dynamics or not stats.rows:
            return {"peak": None, "rms": None, "limit": actuator.force_limit, "margin": None, "violations": None}
        tau = self[f"tau_{actuator.joint}"][1:]
        peak = float(np.abs(tau).max()) if len(tau) else 0.0
        limit = actuator.force_limit
        over = np.nonzero(np.abs(tau) > limit)[0] if limit is not None else np.array([], int)
        return {
            "peak": peak,
            "rms": float(np.sqrt(np.mean(tau**2))) if len(tau) else 0.0,
            "limit": limit,
            "margin": None if limit is None else limit - peak,
            "violations": int(len(over)),
            "first_violation_time": float(self.t[1 + over[0]]) if len(over) else None,
        }

    def _violations(self, stats: _ColumnStats) -> list[dict[str, Any]]:
        """Every limit the run left while no stop watched it (docs/design.md, "Limit violations"):
        a joint's ``position_limits`` (unless ``stops.joint_limits``), its ``velocity_limit``
        (unless ``stops.velocity_limits``) and a reaction wheel's ``speed_limit``.

        Found from the column statistics; only a limit that was left costs a look at its column
        (for the time it was first left).
        """
        stops = self.scenario.stops
        bounds: list[tuple[str, str, float, float]] = []  # (joint, limit, low, high), of value or |speed|
        for j in self.model.joint_names:
            spec = self.model.joint_body(j).joint
            if spec.position_limits and not stops.joint_limits:
                bounds.append((j, "position", *spec.position_limits))
            if spec.velocity_limit and not stops.velocity_limits:
                bounds.append((j, "velocity", -spec.velocity_limit, spec.velocity_limit))
        for law in self.scenario.laws:
            if law.kind == "reaction-wheel":
                wheel = cast("ReactionWheel", law)
                bounds.append((wheel.joint, "wheel_speed", -wheel.speed_limit, wheel.speed_limit))
        out = []
        for joint, limit, low, high in bounds:
            column = joint if limit == "position" else f"{joint}_vel"
            excess = max(low - stats.min(column), stats.max(column) - high)
            if not excess > 0:
                continue
            values = self[column]
            first = int(np.argmax((values < low) | (values > high)))
            name = f"{joint}.{limit}"
            out.append(
                {
                    "limit": name,
                    "bounds": [low, high],
                    "excess": excess,
                    "first_time": float(self.t[first]),
                    "accepted": name in stops.accept_violations,
                }
            )
        return out

    @property
    def unaccepted_violations(self) -> list[str]:
        """The limits the run left that its scenario's ``stops.accept_violations`` does not accept."""
        return [v["limit"] for v in self.summary["violations"] if not v["accepted"]]

    def line(self) -> str:
        """A one-line summary for the terminal."""
        s = self.summary
        speeds = ", ".join(f"{j} {v:.2f}" for j, v in s["max_joint_speed"].items())
        detail = f" ({s['termination_detail']})" if s["termination_detail"] else ""
        left = "; ".join(
            f"{v['limit']} by {v['excess']:.3g} from t={v['first_time']:.3f} s{' (accepted)' if v['accepted'] else ''}"
            for v in s["violations"]
        )
        violations = f" [limits left: {left}]" if left else ""
        return (
            f"{s['scenario']}: {s['status']}{detail}"
            f" at t={s['simulated_time']:.3f} s{violations} | max|roll| {s['max_abs_roll_deg']:.4g} deg"
            f" | max|dx| {s['max_abs_dx'] * 1e3:.3g} mm | max|dy| {s['max_abs_dy'] * 1e3:.3g} mm"
            f" | ee err max {s['ee_max_error'] * 1e3:.3g} mm | max speed {speeds}"
        )

    # --- output -----------------------------------------------------------------------------------
    def save(self, out_dir: str | Path, formats: Sequence[str] = ("csv",)) -> Path:
        """Write timeseries.(csv|npz|parquet|mat), scenario.toml, model.json and, last, summary.json
        (the marker of a complete run; strict JSON, see :func:`aerobalance.outputs.strict_json`)."""
        from .outputs import strict_json

        out = Path(out_dir)
        check_formats(formats)
        out.mkdir(parents=True, exist_ok=True)
        write_timeseries(self.columns, out, formats)
        self.scenario.save(out / "scenario.toml")
        (out / "model.json").write_text(json.dumps(model_description(self.model), indent=2) + "\n")
        (out / "summary.json").write_text(strict_json(self.summary, indent=2) + "\n")
        return out

    def plot(self, out_dir: str | Path | None = None) -> list[Figure] | list[Path]:
        """The study's figure set (see :mod:`aerobalance.plotting`); returns the figures or paths."""
        from . import plotting

        return plotting.figure_set(self, out_dir)


def log_index(model: Model, effects: tuple[str, ...] = ()) -> dict[str, int]:
    """Result column name → column of the kernel log, in the order the columns are presented;
    an effect's columns (:data:`aerobalance.layout.EFFECT_COLUMNS`) only for ``effects`` on."""
    from .layout import COLUMNS, EFFECT_COLUMNS, NCOL, STUDY_COLUMNS

    n = model.n_joints
    raw = {name: i for i, name in enumerate(COLUMNS)}
    index = {k: raw[k] for k in ("t", "x", "y", "roll")}
    for block, fmt in enumerate(("{}", "{}_vel")):
        index.update({fmt.format(j): NCOL + block * n + i for i, j in enumerate(model.joint_names)})
    index.update({k: raw[k] for k in ("ee_x", "ee_y", "ee_x_des", "ee_y_des", "U1", "U2", "vx", "vy", "omega")})
    for block, fmt in ((2, "{}_acc"), (3, "tau_{}")):
        index.update({fmt.format(j): NCOL + block * n + i for i, j in enumerate(model.joint_names)})
    index.update({k: raw[k] for k in STUDY_COLUMNS[13:]})
    index.update({k: raw[k] for effect in effects for k in EFFECT_COLUMNS[effect]})
    return index


class _ColumnStats:
    """Named access to :func:`aerobalance.kernel.column_stats_k` of a log (zeros for an empty one)."""

    def __init__(self, index: dict[str, int], stats: np.ndarray, rows: int) -> None:
        self.index, self.stats, self.rows = index, stats, rows

    def _get(self, kind: int, name: str) -> float:
        return float(self.stats[kind, self.index[name]]) if self.rows else 0.0

    def min(self, name: str) -> float:
        return self._get(0, name)

    def max(self, name: str) -> float:
        return self._get(1, name)

    def sumsq(self, name: str) -> float:
        return self._get(2, name)

    def peak_after_start(self, name: str) -> float:
        return self._get(3, name)

    def max_abs(self, name: str, about: float = 0.0) -> float:
        """max |v − about| over the log (exact: subtraction is monotonic in floating point)."""
        return max(abs(self.max(name) - about), abs(self.min(name) - about)) if self.rows else 0.0
