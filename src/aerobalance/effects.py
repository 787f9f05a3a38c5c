"""The rotors and the sensors of a real S1000 (issue 19; docs/rotors-and-sensing.md), as scenario data.

``[rotors]`` puts eight rotors with thrust limits and a first-order lag between the controller and
the UAV (the ``plant`` stage); ``[sensors]`` puts a gyro, an accelerometer with a complementary
filter and a position sensor, each with its noise and latency, between the UAV and the
controllers (the ``measure`` stage). Both are off unless a scenario has the table (or names the
profile ``realistic = "s1000"``). This module turns them into the kernel's parameters and the
sensors' noise series; the compiled kernels are :mod:`aerobalance.flight`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import layout as L
from .model import field_error

S1000_DIAGONAL = 1.045  # m, motor-to-motor diagonal wheelbase (DJI S1000 specifications)
S1000_MAX_TAKEOFF = 11.0  # kg (DJI S1000 specifications)
THRUST_TO_WEIGHT = 2.0  # assumed at the maximum take-off mass (docs/rotors-and-sensing.md)
GRAVITY = 9.81  # m/s², for the thrust limit's default only


@dataclass(frozen=True)
class Rotors:
    """The S1000's eight rotors (docs/rotors-and-sensing.md, "Rotors").

    Parameters
    ----------
    diagonal : float
        m, the motor-to-motor wheelbase: the rotors sit on a circle of half that radius, one
        every 45° from 22.5° off the roll axis (the X configuration), spinning in turn either way.
    thrust_min, thrust_max : float
        N per rotor: idle thrust, and thrust-to-weight 2 at the 11 kg take-off mass over 8 rotors.
    time_constant : float
        s, the motor and propeller's first-order lag; 0: none.
    rise_time_constant, fall_time_constant : float, optional
        s, separate constants for a rising and a falling thrust (default: ``time_constant``).
    rate_limit : float, optional
        N/s, the largest change of one rotor's thrust (default: none).
    """

    diagonal: float = S1000_DIAGONAL
    thrust_min: float = 0.5
    thrust_max: float = round(THRUST_TO_WEIGHT * S1000_MAX_TAKEOFF * GRAVITY / L.ROTORS, 2)
    time_constant: float = 0.05
    rise_time_constant: float | None = None
    fall_time_constant: float | None = None
    rate_limit: float | None = None

    def __post_init__(self) -> None:
        if not self.thrust_max > self.thrust_min:
            raise field_error("rotors.thrust_max", f"> rotors.thrust_min = {self.thrust_min:g} N", self.thrust_max)

    def levers(self) -> np.ndarray:
        """m, each rotor's arm in the roll plane (body x): its position projected on it."""
        angles = np.radians(22.5 + 45.0 * np.arange(L.ROTORS))
        return 0.5 * self.diagonal * np.sin(angles)

    def allocation(self) -> tuple[np.ndarray, np.ndarray]:
        """(a, g): the thrust per N of U1 and per N·m of U2, the first two columns of the
        pseudo-inverse of [1; lever; spin] (rows: collective, roll, yaw moment per unit drag)."""
        spin = (-1.0) ** np.arange(L.ROTORS)
        pinv = np.linalg.pinv(np.vstack([np.ones(L.ROTORS), self.levers(), spin]))
        return pinv[:, 0].copy(), pinv[:, 1].copy()

    def roll_authority(self) -> float:
        """N·m, the largest |U2| with every rotor within its limits at some collective: rotors i
        and j both fit while U2 (g_j/a_j − g_i/a_i) <= T_max/a_j − T_min/a_i, so the smallest such
        bound over rotor pairs, either sign of U2 (the same for the S1000's symmetric layout)."""
        a, g = self.allocation()
        ratio = g / a
        best = math.inf
        for i in range(L.ROTORS):
            for j in range(L.ROTORS):
                slope = abs(ratio[j] - ratio[i])
                if slope > 1e-12:
                    best = min(best, (self.thrust_max / a[j] - self.thrust_min / a[i]) / slope)
        return best

    def parameters(self, dt: float) -> dict[int, float]:
        """The kernel's float parameters ``{index: value}`` at the step ``dt``."""
        a, g = self.allocation()
        par = {L.P_ROTOR_LEVER + i: v for i, v in enumerate(self.levers())}
        par.update({L.P_ROTOR_COLLECTIVE + i: v for i, v in enumerate(a)})
        par.update({L.P_ROTOR_ROLL + i: v for i, v in enumerate(g)})
        par[L.P_THRUST_MIN], par[L.P_THRUST_MAX] = self.thrust_min, self.thrust_max
        par[L.P_ROLL_AUTHORITY] = self.roll_authority()
        for tau, (decay, mean) in (
            (self.rise_time_constant, (L.P_DECAY_RISE, L.P_MEAN_RISE)),
            (self.fall_time_constant, (L.P_DECAY_FALL, L.P_MEAN_FALL)),
        ):
            par[decay], par[mean] = lag_step(self.time_constant if tau is None else tau, dt)
        par[L.P_MAX_STEP] = math.inf if self.rate_limit is None else self.rate_limit * dt
        return par


def lag_step(tau: float, dt: float) -> tuple[float, float]:
    """(e^(−Δt/τ), τ/Δt (1 − e^(−Δt/τ))): a first-order lag's decay over one step and the mean
    of its remaining gap over the step, for a command held over it (both 0 for τ = 0)."""
    if tau == 0:
        return 0.0, 0.0
    decay = math.exp(-dt / tau)
    return decay, -math.expm1(-dt / tau) * tau / dt


@dataclass(frozen=True)
class Sensors:
    """The S1000's sensors and its roll estimate (docs/rotors-and-sensing.md, "Sensors").

    Parameters
    ----------
    seed : int
        Seed of every noise series (the same seed, the same bits).
    gyro_noise_density : float
        rad/s/√Hz (Bosch BMI088: 0.014 °/s/√Hz).
    gyro_bias_walk : float
        rad/s/√s, the gyro bias's random walk (a MEMS gyro of the Kalibr noise model's class).
    gyro_bias : float
        rad/s, the bias at the start.
    accel_noise_density : float
        m/s²/√Hz (BMI088: 175 µg/√Hz).
    filter_gain : float
        1/s, the complementary filter's gain on the accelerometer's roll (its crossover).
    imu_latency : float
        s, from the IMU's sample to the controller.
    position_noise : float
        m, σ of each position sample (x and y; RTK GNSS, u-blox ZED-F9P: 0.01 m).
    velocity_noise : float
        m/s, σ of each velocity sample (ZED-F9P: 0.05 m/s).
    position_rate : float
        Hz, the position sensor's output rate.
    position_latency : float
        s, from the position sample to the controller.
    """

    seed: int = 0
    gyro_noise_density: float = round(math.radians(0.014), 7)
    gyro_bias_walk: float = 2e-5
    gyro_bias: float = 0.0
    accel_noise_density: float = round(175e-6 * GRAVITY, 7)
    filter_gain: float = 1.0
    imu_latency: float = 0.002
    position_noise: float = 0.01
    velocity_noise: float = 0.05
    position_rate: float = 10.0
    position_latency: float = 0.05

    def delays(self, dt: float) -> tuple[int, int, int]:
        """(IMU delay, position delay, position sample period), in steps of ``dt``."""
        return (
            int(round(self.imu_latency / dt)),
            int(round(self.position_latency / dt)),
            max(1, int(round(1.0 / (self.position_rate * dt)))),
        )

    def series(self, n_steps: int, dt: float) -> dict[str, np.ndarray]:
        """The noise of every step, seeded (:data:`aerobalance.layout.SERIES` columns): white noise
        of density N sampled every Δt has σ = N/√Δt; the bias walks by σ_b √Δt per step (the
        Kalibr IMU noise model)."""
        rng = np.random.default_rng(self.seed)
        rows = n_steps + 1

        def white(sigma: float) -> np.ndarray:
            return sigma * rng.standard_normal(rows)

        walk = self.gyro_bias_walk * math.sqrt(dt) * rng.standard_normal(rows)
        walk[0] = 0.0
        root = math.sqrt(dt)
        return {
            "gyro_noise": white(self.gyro_noise_density / root),
            "gyro_bias": self.gyro_bias + np.cumsum(walk),
            "accel_noise_x": white(self.accel_noise_density / root),
            "accel_noise_y": white(self.accel_noise_density / root),
            "position_noise_x": white(self.position_noise),
            "position_noise_y": white(self.position_noise),
            "velocity_noise_x": white(self.velocity_noise),
            "velocity_noise_y": white(self.velocity_noise),
        }


# the named profiles: what ``realistic = "<name>"`` turns on, each effect at its documented defaults
PROFILES: dict[str, tuple[str, ...]] = {"s1000": ("rotors", "sensors")}
EFFECT_TABLES: dict[str, type] = {"rotors": Rotors, "sensors": Sensors}


def with_profile(d: dict[str, Any]) -> dict[str, Any]:
    """A scenario table with its ``realistic`` profile expanded: each effect the profile names
    and the table does not set, at its defaults (the written scenario keeps the tables)."""
    if "realistic" not in d:
        return d
    name = d["realistic"]
    if name not in PROFILES:
        raise field_error("realistic", f"one of {', '.join(PROFILES)}", name)
    out = {k: v for k, v in d.items() if k != "realistic"}
    for effect in PROFILES[name]:
        out.setdefault(effect, {})
    return out


def kernel_parameters(scenario: Any, par: np.ndarray, ipar: np.ndarray) -> None:
    """Write the rotors' and the sensors' parameters of ``scenario`` into ``par`` and ``ipar``
    (the integer ones stay neutral when an effect is off: one delay row, a period of one step)."""
    ipar[L.I_POS_PERIOD] = 1
    ipar[L.I_DELAY_ROWS] = 1
    if scenario.rotors is not None:
        ipar[L.I_ROTORS] = 1
        for i, v in scenario.rotors.parameters(scenario.dt).items():
            par[i] = v
    if scenario.sensors is not None:
        ipar[L.I_SENSORS] = 1
        imu, pos, period = scenario.sensors.delays(scenario.dt)
        ipar[L.I_IMU_DELAY], ipar[L.I_POS_DELAY], ipar[L.I_POS_PERIOD] = imu, pos, period
        ipar[L.I_DELAY_ROWS] = max(imu, pos) + 1
        par[L.P_FILTER_GAIN] = scenario.sensors.filter_gain


def fill_series(scenario: Any, series: np.ndarray) -> None:
    """The sensors' noise into their columns of ``series`` (zero when the sensors are off)."""
    if scenario.sensors is None:
        return
    for name, column in scenario.sensors.series(series.shape[0] - 1, scenario.dt).items():
        series[:, L.SERIES.index(name)] = column
