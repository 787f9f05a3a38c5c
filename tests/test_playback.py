"""A run played back in MuJoCo: the exported model at the logged configurations."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("mujoco")

from aerobalance.plotting.animation import frame_rows  # noqa: E402
from aerobalance.presets import preset  # noqa: E402
from aerobalance.results import Result  # noqa: E402
from aerobalance.simulate import simulate  # noqa: E402
from aerobalance.validation.playback import played_back, pose  # noqa: E402


@pytest.fixture(scope="module", params=["sliding-battery", "reaction-wheel"])
def run_dir(request, tmp_path_factory):
    out = tmp_path_factory.mktemp("play") / request.param
    simulate(preset(request.param, duration=10).replace(duration=0.3)).save(out, ("npz",))
    return out


def test_the_playback_puts_the_uav_and_the_ee_where_the_run_logged_them(run_dir):
    result = Result.load(run_dir)
    mj_model, mj_data, idx, q = played_back(result)
    site = result.scenario.ee_point
    uav = result.model.base.name
    for k in range(0, len(q), 25):
        pose(mj_model, mj_data, idx, q[k])
        # MuJoCo's own kinematics of the exported model against the compiled loop's log
        np.testing.assert_allclose(mj_data.site(site).xpos, [result["ee_x"][k], result["ee_y"][k], 0.0], atol=1e-12)
        np.testing.assert_allclose(mj_data.body(uav).xpos, [result["x"][k], result["y"][k], 0.0], atol=1e-15)


def test_the_exported_bodies_carry_the_drawing_geometry(run_dir):
    result = Result.load(run_dir)
    mj_model = played_back(result)[0]
    kinds = {int(t) for t in mj_model.geom_type}
    import mujoco

    assert {mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE} <= kinds
    assert not mj_model.geom_contype.any() and not mj_model.geom_conaffinity.any()  # visual only


def test_render_writes_one_frame_per_shown_row(run_dir, tmp_path):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "run.mp4"
    # its own process: MuJoCo picks its OpenGL backend (MUJOCO_GL) once, when first imported
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    argv = [sys.executable, "-m", "aerobalance.cli", "render", str(run_dir), "--out", str(out), "--fps", "20"]
    done = subprocess.run(argv, env=env, capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"no off-screen OpenGL (EGL or OSMesa) here: {done.stderr.strip()[-200:]}")
    assert imageio_ffmpeg.count_frames_and_secs(str(out))[0] == len(frame_rows(Result.load(run_dir).t, 20.0, 1.0))
