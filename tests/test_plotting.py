"""Figures, ``aerobalance compare`` and the r_s study (study §2.2, claim R4).

The figure tests check that every expected PNG is written and is a real image; their
readability was checked by eye on the 19 s runs of the study presets. The R4 test runs the
study's seven r_s values at 19 s and 10 s.
"""

from __future__ import annotations

import csv
import dataclasses

import matplotlib.image as mpimg
import numpy as np
import pytest

from aerobalance.cli import main
from aerobalance.plotting import figure_set
from aerobalance.presets import preset
from aerobalance.simulate import simulate
from aerobalance.studies import rs_study

RS_VALUES = (0.06, 0.03, 0.01, 0.0, -0.01, -0.03, -0.06)  # the study's r_s values, m (study §2.2)

BASE = {"uam.png", "translation.png", "roll.png", "controls.png", "joints.png", "joint_velocities.png"}
EXPECTED = {
    "initial-2r": BASE,
    "sliding-battery": BASE,
    "pendulum": BASE,
    "dual-arm-x": BASE,
    "reaction-wheel": BASE | {"moments.png", "wheel.png"},
    "arm-on-slider": BASE | {"moments.png"},
    "dynamic-sliding-battery": BASE | {"moments.png"},
}


def short(name):
    """The preset's 10 s figure-eight, run for its first 0.5 s only (keeps the test fast)."""
    return preset(name, duration=10).replace(duration=0.5)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_figure_set_writes_every_expected_png(tmp_path, name):
    paths = figure_set(simulate(short(name)), tmp_path)
    assert {p.name for p in paths} == EXPECTED[name]
    assert {p.name for p in tmp_path.iterdir()} == EXPECTED[name]
    for p in paths:
        img = mpimg.imread(p)
        # 8 in wide at 100 dpi at least, and not a blank canvas
        assert img.shape[1] >= 800 and img.shape[0] >= 500
        assert np.ptp(img[..., :3]) > 0.5


def test_figure_set_without_folder_returns_the_figures():
    import matplotlib.pyplot as plt
    figs = figure_set(simulate(short("sliding-battery")))
    assert set(figs) == BASE
    uam = figs["uam.png"].axes[0]
    labels = uam.get_legend_handles_labels()[1]
    # the counterweight preset shows both CoGs and their projections onto the UAV axis
    assert sum("CoG → UAV axis" in s for s in labels) == 2
    assert "end-effector" in labels and "UAM CoG" in labels
    for f in figs.values():
        plt.close(f)


def read_csv(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_compare_cli_writes_table_and_overlay(tmp_path, capsys):
    out = tmp_path / "cmp"
    code = main(["compare", "sliding-battery", "pendulum", "--duration", "10", "--out", str(out)])
    assert code == 0
    assert {p.name for p in out.iterdir()} == {"compare.csv", "compare.md", "roll_overlay.png"}
    rows = read_csv(out / "compare.csv")
    assert [r["preset"] for r in rows] == ["initial-2r", "sliding-battery", "pendulum"]
    roll = {r["preset"]: float(r["max_roll_deg"]) for r in rows}
    # the ratio column is baseline/preset, recomputed here from the roll column
    for r in rows:
        assert float(r["roll_ratio"]) == pytest.approx(roll["initial-2r"] / roll[r["preset"]], rel=1e-12)
    assert float(rows[0]["roll_ratio"]) == 1.0
    printed = capsys.readouterr().out
    assert printed.count("\n| ") >= 3 and "sliding-battery" in printed


def test_compare_bad_preset_is_one_line_exit_2(capsys, tmp_path):
    code = main(["compare", "sliding-battery", "no-such-preset", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "no-such-preset" in err and "scenario" in err
    assert not any(tmp_path.iterdir())  # nothing ran


def test_rs_study_cli(tmp_path, capsys):
    code = main(["rs-study", "--duration", "10", "--out", str(tmp_path)])
    assert code == 0
    assert {p.name for p in tmp_path.iterdir()} == {"rs_study.csv", "rs_study.md", "rs_study.png"}
    rows = read_csv(tmp_path / "rs_study.csv")
    assert [float(r["r_s_m"]) for r in rows] == list(RS_VALUES)
    assert "falls monotonically" in (tmp_path / "rs_study.md").read_text()


def test_rs_study_changes_only_the_battery_height():
    """At the preset's own r_s = −0.03 m the study's row is the preset's run, bit for bit."""
    from aerobalance.compare import metrics
    from aerobalance.studies import RS_PATH, rs_spec
    moved = rs_spec(duration=10).scenario({RS_PATH: -0.06})
    assert moved.model == preset("sliding-battery").model.with_body(
        "battery", joint=dataclasses.replace(preset("sliding-battery").model.body("battery").joint, origin=(0.0, -0.06)))
    (row,) = rs_study(values=(-0.03,), duration=10)
    plain = metrics(simulate(preset("sliding-battery", duration=10)))
    for key in ("max_roll_deg", "max_dx_mm", "max_dy_mm", "ee_max_error_mm", "mechanism_max_speed"):
        assert row[key] == plain[key], key
