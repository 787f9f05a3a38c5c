"""The trajectory conformance checks (scikit-learn's ``check_estimator`` idea).

:func:`check_trajectory` holds one trajectory to the contract of
:class:`~aerobalance.trajectories.base.Trajectory`; ``tests/test_trajectories.py`` runs it on every
registered trajectory, so a new one is checked without being named there, and a user can run it on
their own class before registering it. Each check compares the trajectory with an independent
reference: its own position (finite differences), its TOML form (a round trip), and the grid
refinement that separates a continuous curve from one with a jump.
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
import tomli_w

START_TOL = 1e-12  # m: the offset at t = 0 (the start point is the balanced start)
FD_STEP = 1e-5  # s: central-difference step. For f' Lipschitz, |(f(t+h) - f(t-h))/2h - f'(t)|
# <= h/2 max|f''|, with f'' estimated from the sampled f' itself
FD_RTOL = 1e-6  # plus this fraction of the compared derivative's largest magnitude (round-off)
FD_ATOL = 1e-12  # m/s or m/s²
SAMPLES = 2001  # points of the checked grid on [0, duration]
REFINE = 10  # a continuous derivative's largest step between samples shrinks with the grid…
SHRINK = 3.0  # …by at least this factor when the grid is REFINE times finer (a jump does not)
JUMP_ATOL = 1e-9  # below this a step counts as no step at all


def _fail(traj, what: str) -> None:
    raise AssertionError(f"trajectory '{traj.type}' ({type(traj).__name__}): {what}")


def _largest_step(traj, which: int, n: int) -> float:
    t = np.linspace(0.0, traj.duration, n)
    return float(np.abs(np.diff(traj.sample(t)[which], axis=0)).max())


def check_trajectory(trajectory) -> None:
    """Raise AssertionError naming the first broken rule of the trajectory contract.

    Parameters
    ----------
    trajectory : Trajectory or type
        An instance, or a class whose defaults make one.

    Checks: a positive finite ``duration``; ``sample`` returns three finite (n, 2) arrays; zero
    offset at t = 0; velocity and (if ``continuity >= 2``) acceleration equal central differences
    of position and velocity; the position is C^k for the class's ``continuity`` k (the largest
    step of each derivative up to order k between grid points shrinks as the grid is refined);
    the TOML table round-trips through :func:`aerobalance.trajectories.trajectory_from_dict`.
    """
    from .registry import trajectory_from_dict

    traj = trajectory() if isinstance(trajectory, type) else trajectory
    T = traj.duration
    if isinstance(T, bool) or not isinstance(T, (int, float)) or not (math.isfinite(T) and T > 0):
        _fail(traj, f"duration must be a finite number > 0 s, got {T!r}")
    t = np.linspace(0.0, T, SAMPLES)
    out = traj.sample(t)
    if len(out) != 3:
        _fail(traj, "sample(t) must return (pos, vel, acc)")
    for name, a in zip(("pos", "vel", "acc"), out):
        a = np.asarray(a)
        if a.shape != (len(t), 2) or not np.isfinite(a).all():
            _fail(traj, f"sample(t) {name} must be finite with shape ({len(t)}, 2), got {a.shape}")
    pos, vel, acc = out
    if np.abs(pos[0]).max() > START_TOL:
        _fail(traj, f"offset at t = 0 must be (0, 0) m, got {tuple(pos[0])}")
    inner = t[(t > FD_STEP) & (t < T - FD_STEP)]
    ahead, behind = traj.sample(inner + FD_STEP), traj.sample(inner - FD_STEP)
    _, v_in, a_in = traj.sample(inner)
    derivatives = [("velocity", 0, v_in)] + ([("acceleration", 1, a_in)] if traj.continuity >= 2 else [])
    for name, of, want in derivatives:
        fd = (ahead[of] - behind[of]) / (2 * FD_STEP)
        err = np.abs(fd - want).max()
        slope = np.abs(np.diff(want, axis=0)).max() / (inner[1] - inner[0])
        if err > FD_STEP / 2 * slope + FD_RTOL * np.abs(want).max() + FD_ATOL:
            k = int(np.abs(fd - want).max(axis=1).argmax())
            _fail(traj, f"{name} differs from the central difference by {err:.3g} (at t = {inner[k]:.6g} s)")
    for order, name in ((1, "velocity"), (2, "acceleration"))[: traj.continuity]:
        coarse, fine = _largest_step(traj, order, SAMPLES), _largest_step(traj, order, REFINE * (SAMPLES - 1) + 1)
        if fine > JUMP_ATOL and fine > coarse / SHRINK:
            _fail(
                traj,
                f"claims C^{traj.continuity} but its {name} jumps (largest step {fine:.3g} "
                f"on a {REFINE}x finer grid, {coarse:.3g} before)",
            )
    table = tomllib.loads(tomli_w.dumps({"trajectory": traj.to_dict()}))["trajectory"]
    back = trajectory_from_dict(table)
    if back != traj:
        _fail(traj, f"TOML round trip gives {back!r}")
