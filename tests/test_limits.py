"""Limits that are honest (issue 16, item 4): a run that leaves a joint's position or velocity
limit, or a reaction wheel's speed limit, while no stop watches it, ends ``completed-with-violations``,
names each limit left (when first, by how much) and makes ``aerobalance run`` exit 1 unless the
scenario's ``stops.accept_violations`` or ``--allow-violations`` accepts it."""

import dataclasses

import numpy as np
import pytest
import tomli_w

import aerobalance as ab
from aerobalance import cli
from aerobalance.balancing import ReactionWheel
from aerobalance.model import ModelError


def _slow_wheel(accept=()):
    """The reaction wheel's 10 s run with a 100 rad/s speed limit: its wheel peaks at 141 rad/s."""
    scenario = ab.preset("reaction-wheel", duration=10.0, laws=(ReactionWheel("qw", speed_limit=100.0),))
    return scenario.replace(stops=dataclasses.replace(scenario.stops, accept_violations=tuple(accept)))


def test_a_wheel_past_its_speed_limit_is_named_with_its_excess_and_first_time():
    r = ab.simulate(_slow_wheel())
    s = r.summary
    assert s["termination"] == "completed" and s["status"] == "completed-with-violations"
    (violation,) = s["violations"]
    speed = np.abs(r["qw_vel"])
    assert violation["limit"] == "qw.wheel_speed" and not violation["accepted"]
    assert violation["excess"] == pytest.approx(speed.max() - 100.0, rel=1e-12)
    assert violation["first_time"] == r.t[np.flatnonzero(speed > 100.0)[0]]
    assert r.unaccepted_violations == ["qw.wheel_speed"]
    assert "completed-with-violations" in r.line() and "qw.wheel_speed" in r.line()


def test_the_slider_leaving_its_rail_is_a_position_violation():
    # the study's explicit Euler grows arm-on-slider's undamped mode: by 60 s the battery leaves its
    # ±0.125 m rail (docs/equations.md, time-stepping scheme)
    r = ab.simulate(ab.preset("arm-on-slider", duration=19.0).replace(duration=60.0, scheme="euler"))
    qc = r["qc"]
    by_limit = {v["limit"]: v for v in r.summary["violations"]}
    assert by_limit["qc.position"]["excess"] == pytest.approx(np.abs(qc).max() - 0.125, rel=1e-12)
    assert by_limit["qc.position"]["first_time"] == r.t[np.flatnonzero(np.abs(qc) > 0.125)[0]]


def test_a_stop_at_the_limits_is_not_also_a_violation():
    scenario = ab.preset("sliding-battery-3r", duration=19.0)
    stopped = ab.simulate(scenario.replace(stops=dataclasses.replace(scenario.stops, joint_limits=True)))
    assert stopped.termination == stopped.summary["status"] == "joint-limit"
    assert not any(v["limit"].endswith(".position") for v in stopped.summary["violations"])


def test_a_run_within_its_limits_is_completed():
    assert ab.simulate(_slow_wheel().replace(duration=1.0)).summary["status"] == "completed"


def _scenario_file(tmp_path, scenario):
    path = tmp_path / "wheel.toml"
    path.write_text(tomli_w.dumps(scenario.to_dict()))
    return path


def test_cli_exits_1_naming_the_violation_and_0_when_allowed(tmp_path, capsys):
    path = _scenario_file(tmp_path, _slow_wheel())
    assert cli.main(["run", str(path), "--out", str(tmp_path / "a"), "--no-plots"]) == 1
    line = capsys.readouterr().out.splitlines()[0]
    assert "completed-with-violations" in line and "qw.wheel_speed by" in line
    argv = ["run", str(path), "--out", str(tmp_path / "b"), "--no-plots", "--allow-violations"]
    assert cli.main(argv) == 0


def test_a_scenario_that_accepts_its_violation_exits_0(tmp_path, capsys):
    path = _scenario_file(tmp_path, _slow_wheel(accept=["qw.wheel_speed"]))
    assert cli.main(["run", str(path), "--out", str(tmp_path / "a"), "--no-plots"]) == 0
    assert "(accepted)" in capsys.readouterr().out
    assert ab.load(tmp_path / "a" / "scenario.toml").stops.accept_violations == ("qw.wheel_speed",)


@pytest.mark.parametrize("accepted", ["qx.position", "qw.speed", "qw"])
def test_an_unknown_accepted_limit_is_a_one_line_error(accepted):
    with pytest.raises(ModelError, match=r"^stops.accept_violations\[0\]: must be '<joint>.<limit>'"):
        _slow_wheel(accept=[accepted])


def test_the_study_presets_accept_the_limits_the_study_itself_exceeds():
    # the wheel speed of §3.1 (claim R9) and q̇2 of the 3R arm with the slider (§4.2, claim R21)
    assert ab.preset("reaction-wheel").stops.accept_violations == ("qw.wheel_speed",)
    assert ab.preset("sliding-battery-3r").stops.accept_violations == ("q2.velocity",)
    assert ab.preset("initial-2r").stops.accept_violations == ()
