"""A run played back in MuJoCo: the logged configurations set as ``qpos`` of the exported model
(:func:`aerobalance.validation.mjcf.to_mjcf`), for the viewer (``aerobalance view``) or drawn
off-screen into a video (``aerobalance render``; MuJoCo's ``Renderer`` on EGL, or OSMesa, set by
``MUJOCO_GL``). Positions only: nothing is simulated by MuJoCo here.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from ..plotting.animation import frame_rows


def _mujoco():
    os.environ.setdefault("MUJOCO_GL", "egl")  # off-screen without a display; osmesa also works
    import mujoco

    return mujoco


def played_back(result):
    """(mujoco model, data, qpos addresses, configurations) of a run's playback."""
    from .mjcf import joint_qpos_indices, to_mujoco

    mj_model = to_mujoco(result.model)
    return mj_model, _mujoco().MjData(mj_model), joint_qpos_indices(result.model, mj_model), result.q()


def pose(mj_model, mj_data, idx, q) -> None:
    """Set the configuration ``q`` (our order) and MuJoCo's positions from it (no dynamics)."""
    mj_data.qpos[idx] = q
    _mujoco().mj_kinematics(mj_model, mj_data)


def camera(mujoco, result):
    """A free camera looking at the plane of motion square on (world z towards it), the run's
    UAV and EE paths in view."""
    cam = mujoco.MjvCamera()
    xs = np.concatenate([result["x"], result["ee_x"]])
    ys = np.concatenate([result["y"], result["ee_y"]])
    cam.lookat[:] = ((xs.min() + xs.max()) / 2, (ys.min() + ys.max()) / 2, 0.0)
    cam.distance = 1.3 * max(np.ptp(xs) + 0.8, np.ptp(ys) + 0.5)
    cam.azimuth, cam.elevation = 90.0, -90.0
    return cam


def render(result, out, fps: float = 30.0, speed: float = 1.0, size=(720, 1280)) -> tuple[Path, int]:
    """Write the playback as an MP4 (through the ``animation`` extra's ffmpeg); (path, frames)."""
    import imageio_ffmpeg

    mujoco = _mujoco()
    mj_model, mj_data, idx, q = played_back(result)
    mj_model.vis.global_.offheight, mj_model.vis.global_.offwidth = size
    mj_model.vis.headlight.ambient[:] = 0.5  # the bodies lit evenly, seen square on
    rows = frame_rows(result.t, fps, speed)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    cam = camera(mujoco, result)
    with mujoco.Renderer(mj_model, *size) as renderer:
        writer = imageio_ffmpeg.write_frames(str(out), (size[1], size[0]), fps=fps, macro_block_size=8)
        writer.send(None)
        for k in rows:
            pose(mj_model, mj_data, idx, q[k])
            renderer.update_scene(mj_data, camera=cam)
            writer.send(np.ascontiguousarray(renderer.render()))
        writer.close()
    return out, len(rows)


def view(result, speed: float = 1.0) -> None:
    """Play the run back in MuJoCo's interactive viewer (needs a display), looping until closed."""
    import mujoco.viewer

    mj_model, mj_data, idx, q = played_back(result)
    dt = float(result.t[1] - result.t[0]) if len(result.t) > 1 else 1.0
    with mujoco.viewer.launch_passive(mj_model, mj_data) as viewer:
        viewer.cam.azimuth, viewer.cam.elevation = 90.0, -90.0
        while viewer.is_running():
            start = time.perf_counter()
            for k in range(len(q)):
                if not viewer.is_running():
                    return
                pose(mj_model, mj_data, idx, q[k])
                viewer.sync()
                time.sleep(max(0.0, start + k * dt / speed - time.perf_counter()))
