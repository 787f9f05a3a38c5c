"""600 s holds under the default scheme (issue 16, item 3): every preset's trajectory (the 19 s
figure-eight, or the picking path), then held at rest to 600 s. Nothing may grow after the first
20 s: the UAV's horizontal speed, the end-effector error and every joint speed peak in the second
half of [20 s, 600 s] at most 1.5× their peak in the first half (a mode growing at 1.4e-3 /s or
faster does more; the numerical growth measured under Euler is 0.044 /s and faster).

The UAV's x is uncontrolled (study §1.2.3), so the horizontal momentum the trajectory leaves carries
it on at a constant speed (sliding-battery: |Δx| 0.25 mm at 310 s, 0.48 mm at 600 s, at 0.8 µm/s,
under either scheme): its |Δx| is judged by its rate, the UAV's horizontal speed, which a numerical
growth would raise.

Six presets do not hold, under either scheme, for causes that are not the time stepping (their
growth does not shrink with Δt); they are strict xfails naming the cause, so a fix shows here. The
study's explicit Euler also grows ``arm-on-slider`` and ``dynamic-sliding-battery`` (singular at 79 s,
crash at 326 s) and blows ``arm-on-slider-3r`` up at 85 s; docs/design.md, "Time stepping".
"""

from __future__ import annotations

import numpy as np
import pytest

import aerobalance as ab
from aerobalance.balancing import gravity_moment

HOLD = 600.0  # s
MOTION = 20.0  # s: the trajectory's part (19 s figure-eight, 20 s picking path)
GROWTH = 1.5  # the second half's peak over the first half's, after MOTION

UNBOUNDED = {
    # the 3R zero-torque arms on the assumed 3R geometry (docs/redundant.md; issue 16 items 1-2)
    "initial-3r": "3R zero torque without its gravity term: the held arm drifts to a singular configuration (26.7 s)",
    "pick/initial-3r": "as initial-3r, with the payload: singular at 23.2 s",
    "pick/sliding-battery-3r": "singular at 18.4 s, within its own picking path",
    # the held payload's weight is an external moment on the zero-torque arm side, which the arm must
    # absorb: a mode that grows at ≈ 0.04 /s whatever Δt (ee-error stop at 116 s; 147 s at 0.5 ms)
    "pick/arm-on-slider": "payload on the zero-torque arm side: grows at ≈ 0.04 /s, ee-error at 116 s",
    "pick/arm-on-slider-3r": "payload on the zero-torque arm side: ee-error at 182 s",
    # a slow mode of the redundant arm on the slider (minimum norm, nothing holds its null space):
    # the UAV's x-speed ripple grows ×1.34 per minute at Δt = 1 ms and at 0.5 ms alike
    "arm-on-slider-3r": "UAV x-speed ripple grows at 0.005 /s whatever Δt (9.8e-5 m/s by 600 s)",
}


def _hold(name):
    scenario = ab.preset(name, duration=19.0) if not name.startswith("pick/") else ab.preset(name)
    return ab.simulate(scenario.replace(duration=HOLD))


def _peaks(r, values):
    """Peak of |values| in the motion, in the first and in the second half of the hold."""
    t = r.t
    middle = (MOTION + HOLD) / 2
    return [np.abs(values[window]).max() for window in (t <= MOTION, (t > MOTION) & (t <= middle), t > middle)]


def _expected(name):
    return (
        pytest.param(name, marks=pytest.mark.xfail(strict=True, reason=UNBOUNDED[name])) if name in UNBOUNDED else name
    )


@pytest.mark.slow
@pytest.mark.parametrize("name", [_expected(n) for n in ab.preset_names()])
def test_a_600_s_hold_stays_bounded(name):
    r = _hold(name)
    assert r.termination == "completed", f"{name}: {r.termination} at {r.t[-1]:.1f} s"
    wheels = {law.joint for law in r.scenario.laws if law.kind == "reaction-wheel"}
    quantities = {"UAV x speed": r["vx"], "ee error": r["ee_error"]}
    quantities |= {f"{j} speed": r[f"{j}_vel"] for j in r.model.joint_names if j not in wheels}
    for label, values in quantities.items():
        motion, first, second = _peaks(r, values)
        print(f"{name} {label}: {motion:.3g} (motion), {first:.3g}, {second:.3g} (hold halves)")
        assert second <= GROWTH * first, f"{name}: {label} grows in the hold: {first:.3g} then {second:.3g}"


@pytest.mark.slow
def test_the_held_wheel_absorbs_the_arms_gravity_moment():
    # the wheel's speed is no numerical growth: with the arm still it spins up at T/I_RW, T the
    # held arm's gravity moment, which it must keep off the UAV (study §3.1, claim R9)
    r = _hold("reaction-wheel")
    scenario = r.scenario
    q_end = np.array([r[c][-1] for c in ("x", "y", "roll")] + [r[j][-1] for j in scenario.model.joint_names])
    arm = list(scenario.bodies.torque)
    inertia = scenario.model.joint_body("qw").inertia
    late = r.t > HOLD - 100.0
    rate = np.polyfit(r.t[late], r["qw_vel"][late], 1)[0]
    assert rate == pytest.approx(gravity_moment(scenario.model, q_end, arm) / inertia, rel=1e-3)
    assert r.summary["status"] == "completed-with-violations"  # past 600 rad/s, accepted by the preset
    assert not r.unaccepted_violations
