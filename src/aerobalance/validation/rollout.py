"""MuJoCo's own C rollout of a model, for the speed comparison of ``aerobalance bench``."""

from __future__ import annotations

import time

import mujoco
import numpy as np
from mujoco import rollout

from .mjcf import joint_qpos_indices, to_mujoco


def rollout_seconds(model, q0, controls, dt: float, integrator: str, repeat: int = 3) -> float:
    """Best wall time (s) of ``mujoco.rollout`` over ``len(controls)`` steps of size ``dt``.

    Parameters
    ----------
    model : Model
    q0 : array (3 + n,)
        Start configuration (m, rad), at rest.
    controls : array (steps, 3 + n)
        Generalized forces per step, our ``q`` order (N, N, N·m, then per joint).
    dt : float
        Step, s.
    integrator : {'Euler', 'RK4'}
    """
    mj = to_mujoco(model, timestep=dt, integrator=integrator)
    data = mujoco.MjData(mj)
    idx = joint_qpos_indices(model, mj)
    data.qpos[idx] = q0
    data.qvel[:] = 0.0
    mujoco.mj_forward(mj, data)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros(mujoco.mj_stateSize(mj, spec))
    mujoco.mj_getState(mj, data, state, spec)
    ctrl = np.zeros((1, len(controls), mj.nu))
    ctrl[0][:, idx] = controls
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        rollout.rollout(mj, data, state[None, :], ctrl)
        best = min(best, time.perf_counter() - t0)
    return best
