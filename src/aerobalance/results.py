"""Result: named time series, summary metrics, save/load (CSV, NPZ, MAT, JSON), provenance."""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import __version__
from .model import model_description

FORMATS = ("csv", "npz", "mat")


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

    scenario: object
    q0: np.ndarray
    columns: dict[str, np.ndarray]
    termination: str
    detail: str = ""
    condition: float = 1.0
    summary: dict = field(default_factory=dict)

    @classmethod
    def from_log(cls, scenario, q0, data, cause, detail_index, cond):
        from .kernel import COLUMNS, NCOL
        model = scenario.model
        names = model.joint_names
        n = len(names)
        raw = {name: data[:, i] for i, name in enumerate(COLUMNS)}
        cols = {k: raw[k] for k in ("t", "x", "y", "roll")}
        cols.update({j: data[:, NCOL + i] for i, j in enumerate(names)})
        cols.update({f"{j}_vel": data[:, NCOL + n + i] for i, j in enumerate(names)})
        cols.update({k: raw[k] for k in ("ee_x", "ee_y", "ee_x_des", "ee_y_des", "U1", "U2")})
        cols.update({k: raw[k] for k in ("vx", "vy", "omega")})
        cols.update({f"{j}_acc": data[:, NCOL + 2 * n + i] for i, j in enumerate(names)})
        cols.update({f"tau_{j}": data[:, NCOL + 3 * n + i] for i, j in enumerate(names)})
        for k in COLUMNS[13:]:
            cols[k] = raw[k]
        detail = names[detail_index] if 0 <= detail_index < n else ""
        r = cls(scenario, np.asarray(q0), cols, cause, detail, float(cond))
        r.summary = r.compute_summary()
        return r

    # --- access ---------------------------------------------------------------------------------
    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    @property
    def t(self) -> np.ndarray:
        return self.columns["t"]

    @property
    def model(self):
        return self.scenario.model

    def q(self) -> np.ndarray:
        """Configurations (N × (3+n)): x, y, φ, q_m."""
        m = self.model
        return np.column_stack([self["x"], self["y"], self["roll"]] + [self[j] for j in m.joint_names])

    def qd(self) -> np.ndarray:
        m = self.model
        return np.column_stack([self["vx"], self["vy"], self["omega"]] + [self[f"{j}_vel"] for j in m.joint_names])

    # --- metrics ----------------------------------------------------------------------------------
    def compute_summary(self) -> dict:
        m = self.model
        ee_err = np.hypot(self["ee_x"] - self["ee_x_des"], self["ee_y"] - self["ee_y_des"])
        s = {
            "scenario": self.scenario.name,
            "termination": self.termination,
            "termination_detail": self.detail,
            "condition_at_stop": self.condition if self.termination == "singular" else None,
            "simulated_time": float(self.t[-1]) if len(self.t) else 0.0,
            "planned_time": self.scenario.run_duration,
            "steps": int(len(self.t)),
            "dt": self.scenario.dt,
            "max_abs_roll": _max_abs(self["roll"]),
            "max_abs_roll_deg": math.degrees(_max_abs(self["roll"])),
            "max_roll": float(self["roll"].max()) if len(self.t) else 0.0,
            "min_roll": float(self["roll"].min()) if len(self.t) else 0.0,
            "max_abs_dx": _max_abs(self["x"] - self.q0[0]),
            "max_abs_dy": _max_abs(self["y"] - self.q0[1]),
            "ee_rms_error": float(np.sqrt(np.mean(ee_err**2))) if len(ee_err) else 0.0,
            "ee_max_error": _max_abs(ee_err),
            "max_abs_U2": _max_abs(self["U2"]),
            "max_abs_reaction_moment": _max_abs(self["reaction_moment"]),
            # from step 1: step 0 has zero accelerations by convention, so a law lagged by one
            # step (the wheel, DESIGN §9 D7) shows the static moment there once
            "max_abs_net_moment": _max_abs(self["net_moment"][1:]),
            "max_condition": _max_abs(self["cond"]),
            "max_joint_speed": {j: _max_abs(self[f"{j}_vel"]) for j in m.joint_names},
            "max_joint_acceleration": {j: _max_abs(self[f"{j}_acc"]) for j in m.joint_names},
            "joint_range": {j: [float(self[j].min()), float(self[j].max())] if len(self.t) else [0, 0]
                            for j in m.joint_names},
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
        if np.any(self["saturated"] > 0):
            s["saturated_steps"] = int(np.sum(self["saturated"] > 0))
        for law in self.scenario.laws:
            if law.kind == "reaction-wheel":
                speed = _max_abs(self[f"{law.joint}_vel"])
                s["wheel_max_speed"] = speed
                s["wheel_max_acceleration"] = _max_abs(self[f"{law.joint}_acc"])
                s["wheel_speed_limit"] = law.speed_limit
                s["wheel_speed_excess"] = max(0.0, speed - law.speed_limit)
        if self.scenario.payload is not None:
            after = self.t >= self.scenario.payload.grasp_time
            off = np.nonzero(after & (self["contact_force"] <= 0))[0]
            s["lift_off_time"] = float(self.t[off[0]]) if len(off) else None
        s["version"] = __version__
        s["scenario_hash"] = self.scenario.hash()
        return s

    def line(self) -> str:
        """A one-line summary for the terminal."""
        s = self.summary
        speeds = ", ".join(f"{j} {v:.2f}" for j, v in s["max_joint_speed"].items())
        return (f"{s['scenario']}: {s['termination']}{' (' + s['termination_detail'] + ')' if s['termination_detail'] else ''}"
                f" at t={s['simulated_time']:.3f} s | max|roll| {s['max_abs_roll_deg']:.4g} deg"
                f" | max|dx| {s['max_abs_dx'] * 1e3:.3g} mm | max|dy| {s['max_abs_dy'] * 1e3:.3g} mm"
                f" | ee err max {s['ee_max_error'] * 1e3:.3g} mm | max speed {speeds}")

    # --- output -----------------------------------------------------------------------------------
    def save(self, out_dir, formats=("csv",)) -> Path:
        """Write timeseries.(csv|npz|mat), summary.json, scenario.toml and model.json to out_dir."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        for fmt in formats:
            if fmt not in FORMATS:
                raise ValueError(f"format: must be one of {', '.join(FORMATS)}, got {fmt!r}")
        names = list(self.columns)
        if "csv" in formats:
            with open(out / "timeseries.csv", "w", newline="") as fh:
                w = csv.writer(fh)
                w.writerow(names)
                w.writerows(np.column_stack([self.columns[k] for k in names]).tolist())
        if "npz" in formats:
            np.savez_compressed(out / "timeseries.npz", **self.columns)
        if "mat" in formats:
            from scipy.io import savemat
            savemat(out / "timeseries.mat", {k.replace("-", "_"): v for k, v in self.columns.items()})
        (out / "summary.json").write_text(json.dumps(self.summary, indent=2) + "\n")
        self.scenario.save(out / "scenario.toml")
        (out / "model.json").write_text(json.dumps(model_description(self.model), indent=2) + "\n")
        return out

    def plot(self, out_dir=None):
        """The study's figure set (see :mod:`aerobalance.plotting`); returns the figures or paths."""
        from . import plotting
        return plotting.figure_set(self, out_dir)


def _max_abs(a) -> float:
    a = np.asarray(a)
    return float(np.max(np.abs(a))) if a.size else 0.0


def load_timeseries(path) -> dict[str, np.ndarray]:
    """Read a timeseries.csv or .npz back into columns."""
    path = Path(path)
    if path.suffix == ".npz":
        with np.load(path) as z:
            return {k: z[k] for k in z.files}
    with open(path) as fh:
        header = next(csv.reader(fh))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {k: data[:, i] for i, k in enumerate(header)}
