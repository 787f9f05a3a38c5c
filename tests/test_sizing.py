"""Actuator sizing (docs/sizing.md) against a hand computation from one run's logged columns.

The hand computation is Newton's law for the balancer's body alone, from the logged UAV state and
joint columns, with the accelerations taken as the loop takes them (backward differences of the
logged velocities, zero at step 0): it shares no code with the inverse dynamics (recursive
Newton–Euler over the tree) that fills the ``tau_`` columns the sizing reduces.
"""

import math

import numpy as np
import pytest

import aerobalance as ab
from aerobalance import cli
from aerobalance.sizing import size_joints

ROUND_OFF = 1e-9  # of the peak: the two computations differ only in the order of their sums


def _backward(v, dt):
    a = np.zeros_like(v)
    a[1:] = np.diff(v) / dt
    return a


def _slider_force(r: ab.Result) -> np.ndarray:
    """F = m (a_c − g⃗)·e_x for the battery on its rail along the UAV x axis at height r_s: a_c the
    acceleration of its CoG, r = R(φ)(q_c, r_s) from the UAV CoG, e_x = R(φ)(1, 0)."""
    body = r.model.body("battery")
    m, rs, g, dt = body.mass, body.joint.origin[1], r.model.gravity, r.scenario.dt
    phi, w, qc, qcd, qcdd = r["roll"], r["omega"], r["qc"], r["qc_vel"], r["qc_acc"]
    c, s = np.cos(phi), np.sin(phi)
    ex = np.stack([c, s], 1)
    ey = np.stack([-s, c], 1)
    rel = qc[:, None] * ex + rs * ey
    k_cross = lambda v: np.stack([-v[:, 1], v[:, 0]], 1)  # noqa: E731  k × v in the plane
    alpha = _backward(w, dt)
    a_b = np.stack([_backward(r["vx"], dt), _backward(r["vy"], dt)], 1)
    a_c = (
        a_b
        + alpha[:, None] * k_cross(rel)
        - (w**2)[:, None] * rel
        + 2 * (w * qcd)[:, None] * k_cross(ex)
        + qcdd[:, None] * ex
    )
    return m * (a_c[:, 0] * c + a_c[:, 1] * s + g * s)


def _wheel_torque(r: ab.Result) -> np.ndarray:
    """τ = I_w (φ̈ + q̈_w): the wheel spins about its centre at the UAV CoG."""
    inertia = r.model.body("wheel").inertia
    return inertia * (_backward(r["omega"], r.scenario.dt) + r["qw_acc"])


@pytest.mark.parametrize(
    "name, joint, hand",
    [
        ("sliding-battery", "qc", _slider_force),
        ("dynamic-sliding-battery", "qc", _slider_force),
        ("reaction-wheel", "qw", _wheel_torque),
    ],
)
def test_sizing_equals_newton_for_the_balancer_from_the_logged_columns(name, joint, hand):
    r = ab.simulate(ab.preset(name, duration=10.0))
    effort = hand(r)
    speed = r[f"{joint}_vel"]
    row = next(s for s in size_joints(r, "figure-eight 10 s") if s.joint == joint)
    peak = np.abs(effort).max()
    assert np.abs(r[f"tau_{joint}"] - effort).max() <= ROUND_OFF * peak
    assert row.peak_effort == pytest.approx(peak, rel=ROUND_OFF)
    assert row.rms_effort == pytest.approx(math.sqrt(np.mean(effort**2)), rel=ROUND_OFF)
    assert row.peak_speed == np.abs(speed).max()
    assert row.peak_power == pytest.approx(np.abs(effort * speed).max(), rel=ROUND_OFF)
    assert row.energy == pytest.approx(np.abs(effort * speed).sum() * r.scenario.dt, rel=ROUND_OFF)
    assert row.stroke == r[joint].max() - r[joint].min()


def test_the_margins_are_the_model_limits_less_what_was_used():
    r = ab.simulate(ab.preset("sliding-battery", duration=10.0))
    row = next(s for s in size_joints(r, "figure-eight 10 s") if s.joint == "qc")
    lo, hi = r.model.body("battery").joint.position_limits
    assert row.position_margin == min(r["qc"].min() - lo, hi - r["qc"].max())
    assert row.speed_margin == r.model.body("battery").joint.velocity_limit - np.abs(r["qc_vel"]).max()
    assert row.catalogue.startswith(f"linear actuator: ≥ {1e3 * row.stroke:.3g} mm stroke")
    wheel = ab.simulate(ab.preset("reaction-wheel", duration=10.0))
    qw = next(s for s in size_joints(wheel, "figure-eight 10 s") if s.joint == "qw")
    assert qw.continuous and "continuous rotation" in qw.catalogue
    assert qw.speed_margin == wheel.scenario.laws[0].speed_limit - qw.peak_speed


def test_size_writes_one_row_per_joint_and_task(tmp_path, capsys):
    out = tmp_path / "size"
    assert cli.main(["size", "sliding-battery", "--task", "both", "--out", str(out)]) == 0
    text = (out / "sizing.csv").read_text().splitlines()
    joints = ab.preset("sliding-battery").model.joint_names
    assert len(text) == 1 + 3 * len(joints)  # two figure-eights and the picking path
    assert (out / "sizing.md").is_file()
    code = cli.main(["size", "sliding-battery", "--task", "walk", "--out", str(tmp_path / "x")])
    assert code == 2 and "--task: must be one of figure-eight, pick, both" in capsys.readouterr().err
