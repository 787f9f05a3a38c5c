"""Bad input and honest outputs (issue 17): the schema, the CLI's one-line errors, staged run folders,
strict summary JSON, sanitised names, sweep bases and the sweep lock.

Each case below is one the issue measured on 0.1.0 (a traceback, a silent wrong result or a
half-written output); the test states what a user now gets instead.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import tomli_w

import aerobalance as ab
from aerobalance import cli, schema
from aerobalance.effects import Rotors, Sensors
from aerobalance.layout import NCOL
from aerobalance.model import ModelError
from aerobalance.outputs import FolderLock, default_folder, staged_folder, strict_json
from aerobalance.scenario import scenario_from_dict

REPO = Path(__file__).resolve().parents[1]


def _scenario_file(tmp_path, change=None, preset="initial-2r", duration=0.02) -> Path:
    d = ab.preset(preset).to_dict()
    d["duration"] = duration
    if change:
        change(d)
    path = tmp_path / "s.toml"
    path.write_text(tomli_w.dumps(d))
    return path


def _run(argv, capsys):
    code = cli.main(argv)
    err = capsys.readouterr().err
    return code, err


def _one_line(err: str, field: str) -> None:
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert f"{field}: must be " in err, err


# --- the schema -----------------------------------------------------------------------------------------
def _set_path(d, path, value):
    *head, last = path.split(".")
    for k in head:
        d = d[k]
    d[last] = value


# (dotted path, value the issue found accepted or crashing)
SILENT_OR_CRASHING = [
    ("controller.altitude.kd", 1e300),  # ZeroDivisionError inside the compiled loop
    ("controller.roll.kp", "40"),  # a string accepted for a gain
    ("payload.stiffness", 0.0),  # ZeroDivisionError (pick preset below)
    ("model.base.name", 42),  # TypeError
    ("duration", True),  # ran 1 s
    ("stops.ee_error", -0.01),  # silently disabled the stop
    ("solver.damping", math.nan),  # "completed"
    ("solver.nullspace_gain", "x"),
    ("tracking_gain", math.inf),
    ("start.ee", [0.15, -0.3, 0.0]),  # a broadcasting error
    ("dt", 10**400),  # OverflowError
    ("name", "x" * 500),
    ("trajectory.type", ["x"]),  # TypeError (unhashable) in the registry look-up
]


@pytest.mark.parametrize("path, value", SILENT_OR_CRASHING, ids=[p for p, _ in SILENT_OR_CRASHING])
def test_every_unchecked_field_is_refused_in_one_line(path, value):
    d = ab.preset("pick/initial-2r" if path.startswith("payload") else "initial-2r").to_dict()
    _set_path(d, path, value)
    with pytest.raises(ModelError) as exc:
        scenario_from_dict(d)
    msg = str(exc.value)
    assert msg.startswith(f"{path}: must be ") and "\n" not in msg, msg
    assert len(msg) < 300  # a huge value is shown shortened


def test_the_step_budget_refuses_a_run_that_needs_more_than_2_gib():
    """dt = 1e-7 s over 19 s asked for 5.4 GiB and ended in a MemoryError traceback."""
    with pytest.raises(ModelError, match=r"^dt: must be >= 1e-06 s"):
        ab.preset("initial-2r").replace(dt=1e-7)
    s = ab.preset("initial-2r")
    rows_allowed = schema.LOG_BUDGET_BYTES // (8 * (NCOL + 4 * s.model.n_joints))
    assert s.replace(duration=(rows_allowed - 1) * s.dt).n_steps == rows_allowed - 1  # at the budget: allowed
    with pytest.raises(ModelError, match=r"^duration: must be <= .* 2 GiB"):
        s.replace(duration=(rows_allowed + 10) * s.dt)


def test_a_run_has_at_least_one_step():
    """--duration 1e-9 ran zero steps and said 'completed'."""
    with pytest.raises(ModelError, match=r"^duration: must be >= dt"):
        ab.preset("initial-2r").replace(duration=1e-9)


def test_relations_that_would_divide_by_zero_in_the_loop_are_refused():
    s = ab.preset("dynamic-sliding-battery")
    with pytest.raises(ModelError, match=r"^model\.bodies\.battery\.mass: must be > 0 for a dynamic slider"):
        s.replace(model=s.model.with_body("battery", mass=0.0), bodies=s.bodies)
    p = ab.preset("pick/initial-2r")
    with pytest.raises(ModelError, match=r"^model\.gravity: must be > 0 with a payload"):
        p.replace(model=p.model.replace(gravity=0.0), bodies=p.bodies)
    n = ab.preset("initial-3r-nullspace")
    massless = n.model
    for b in n.bodies.cog:
        massless = massless.with_body(b, mass=0.0)
    with pytest.raises(ModelError, match=r"^solver\.nullspace_gain: must be 0 when"):
        n.replace(model=massless, bodies=n.bodies)


def test_a_law_on_a_massless_body_set_is_refused():
    """initial-3r with a massless, inertia-free arm: the zero-torque row is zero, the 3 × 3 stack
    exactly singular, and the compiled loop raised ZeroDivisionError; a massless arm under a
    static law made the start residuals NaN (a scipy ValueError)."""
    for preset, law in (("initial-3r", "zero-reaction-torque"), ("sliding-battery", "static-slider")):
        s = ab.preset(preset)
        model = s.model
        for b in ("link1", "link2", "link3")[: s.model.n_joints - (preset == "sliding-battery")]:
            model = model.with_body(b, mass=0.0, inertia=0.0)
        with pytest.raises(ModelError, match=f"^bodies\\.(zrt|cog): must be bodies of total mass > 0 for {law}"):
            s.replace(model=model, bodies=s.bodies)


def test_every_scenario_field_and_plugin_parameter_is_in_the_schema():
    from aerobalance import scenario as sc

    parts = {
        "": sc.Scenario,
        "controller.": sc.Controller,
        "controller.altitude.": sc.PID,
        "controller.roll.": sc.PID,
        "solver.": sc.Solver,
        "start.": sc.Start,
        "stops.": sc.Stops,
        "bodies.": sc.BodySets,
        "payload.": sc.Payload,
        "rotors.": Rotors,
        "sensors.": Sensors,
        "controller.position.": sc.PositionHold,
        "wind.": sc.Wind,
        "wind.gusts.": sc.Gust,
        "aero.": sc.Aero,
        "surfaces.": sc.Surface,
    }
    assert schema.fields_missing(parts) == []


def test_every_preset_and_every_0_1_0_file_passes_the_schema():
    for name in ab.preset_names():
        scenario_from_dict(ab.preset(name).to_dict())
    for path in sorted((REPO / "tests" / "fixtures" / "v0_1_0").glob("*.toml")):
        ab.load(path)


def test_docs_scenario_md_is_generated_from_the_schema():
    """docs/scenario.md is current: regenerate it with `aerobalance schema --out docs/scenario.md`."""
    assert (REPO / "docs" / "scenario.md").read_text() == schema.markdown()


def test_the_documented_rows_are_the_checked_fields():
    d = ab.preset("dual-arm-xy").to_dict()
    documented = {p for p, _ in schema.fields()}
    assert "controller.roll.kd" in documented and "model.bodies.<body-name>.joint.velocity_limit" in documented
    assert "laws[].<counterweight-arm>.start_height" in documented
    assert len(documented) > 60 and set(d) - {"laws", "trajectory"} <= {p.split(".")[0] for p in documented}


# --- files the CLI cannot read -------------------------------------------------------------------------
@pytest.mark.parametrize(
    "content, words",
    [
        (b"dt = 0.001\n\xff\xfe\n", "UTF-8 text"),  # an undecodable byte: the file named
        (b"x = " + b"[" * 2000 + b"]" * 2000 + b"\n", "nested at most"),  # RecursionError before
        (b"description = '" + b"x" * 2_000_000 + b"'\n", "at most 1024 kB"),
        (b"= = [[\n", "valid TOML"),
    ],
)
def test_unreadable_scenario_files_are_one_line(tmp_path, capsys, content, words):
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    code, err = _run(["run", str(path), "--out", str(tmp_path / "o"), "--no-plots"], capsys)
    assert code == 2 and err.count("\n") == 1 and words in err and str(path) in err, err
    assert not (tmp_path / "o").exists()


def test_a_folder_given_as_scenario_or_sweep_is_one_line(tmp_path, capsys):
    code, err = _run(["run", str(tmp_path), "--no-plots"], capsys)
    assert code == 2 and err.count("\n") == 1 and "not a folder" in err
    code, err = _run(["sweep", str(tmp_path)], capsys)
    assert code == 2 and err.count("\n") == 1 and "not a folder" in err


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--duration", "0"], "argument --duration: must be > 0"),  # ran the default 19 s before
        (["--duration", "nan"], "argument --duration: must be a finite number"),
        (["--duration", "1e9"], "argument --duration: must be <= 1e+06 s"),  # 7.3 TiB asked before
        (["--format", "xyz"], "format: must be one of csv, npz, parquet, mat"),  # failed after the run before
    ],
)
def test_bad_flags_are_one_line_before_anything_runs(tmp_path, capsys, argv, words):
    path = _scenario_file(tmp_path)
    code, err = _run(["run", str(path), "--out", str(tmp_path / "o"), "--no-plots", *argv], capsys)
    assert code == 2 and err.count("\n") == 1 and words in err, err
    assert not (tmp_path / "o").exists()


def test_out_at_a_file_or_under_one_is_one_line(tmp_path, capsys):
    path = _scenario_file(tmp_path)
    f = tmp_path / "file"
    f.write_text("x")
    for out in (f, f / "below"):
        code, err = _run(["run", str(path), "--out", str(out), "--no-plots"], capsys)
        _one_line(err, "--out")
        assert code == 2
    code, err = _run(["export-mjcf", "initial-2r", "--out", str(tmp_path)], capsys)
    _one_line(err, "--out")


def test_an_unexpected_error_is_one_line_naming_the_traceback_file(tmp_path, capsys, monkeypatch):
    import importlib

    simulate = importlib.import_module("aerobalance.simulate")  # the module (the package exports the function)

    def broken(scenario):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(simulate, "simulate", broken)
    code, err = _run(["run", str(_scenario_file(tmp_path)), "--out", str(tmp_path / "o"), "--no-plots"], capsys)
    assert code == 1 and err.count("\n") == 1 and "internal error ZeroDivisionError" in err
    trace = Path(err.split("the full traceback is in ")[1].split(";")[0])
    assert "Traceback (most recent call last)" in trace.read_text() and "broken" in trace.read_text()
    trace.unlink()
    assert not (tmp_path / "o").exists() and not list(tmp_path.glob(".o.*"))  # nothing half-written kept


# --- outputs that cannot lie -----------------------------------------------------------------------------
def test_a_rerun_replaces_the_earlier_run_as_a_whole(tmp_path, capsys):
    out = tmp_path / "o"
    path = _scenario_file(tmp_path)
    assert cli.main(["run", str(path), "--out", str(out), "--no-plots", "--format", "csv,npz"]) == 0
    (out / "wheel.png").write_text("a figure of another run")
    assert cli.main(["run", str(path), "--out", str(out), "--no-plots"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["model.json", "scenario.toml", "summary.json", "timeseries.csv"]
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_a_non_empty_folder_that_is_no_run_is_refused_without_force(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    path = _scenario_file(tmp_path)
    code, err = _run(["run", str(path), "--out", str(out), "--no-plots"], capsys)
    assert code == 2 and "--force" in err and (out / "notes.txt").exists()
    assert cli.main(["run", str(path), "--out", str(out), "--no-plots", "--force"]) == 0
    assert not (out / "notes.txt").exists() and (out / "summary.json").exists()


def test_out_never_replaces_the_working_directory_or_home(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "mine.txt").write_text("keep me")
    path = _scenario_file(tmp_path)
    for out in (".", str(tmp_path.parent), str(Path.home())):
        code, err = _run(["run", str(path), "--out", out, "--no-plots", "--force"], capsys)
        _one_line(err, "--out")
    assert (tmp_path / "mine.txt").exists()


def test_a_failure_inside_the_staged_folder_leaves_the_earlier_run(tmp_path):
    out = tmp_path / "o"
    out.mkdir()
    (out / "summary.json").write_text("{}")
    with pytest.raises(RuntimeError):
        with staged_folder(out) as partial:
            (partial / "timeseries.csv").write_text("t\n0\n")
            raise RuntimeError("killed midway")
    assert [p.name for p in out.iterdir()] == ["summary.json"]
    assert [p.name for p in tmp_path.iterdir()] == ["o"]


# every command that writes a folder stages it: (arguments before --out, the marker of a complete output)
STUDY_COMMANDS = {
    "compare": (["compare", "initial-2r", "sliding-battery", "--duration", "0.05", "--no-plots"], "compare.md"),
    "rs-study": (["rs-study", "--duration", "0.05", "--no-plots"], "rs_study.md"),
    "workspace": (
        ["workspace", "initial-2r", "--directions", "2", "--max-time", "0.05", "--speed", "slow"],
        "workspace.md",
    ),
    "pick": (["pick", "initial-2r", "--no-run-figures"], "pick.md"),
}


@pytest.mark.parametrize("command", STUDY_COMMANDS)
def test_a_study_command_writes_its_folder_whole_or_not_at_all(command, tmp_path, monkeypatch, capsys):
    argv, marker = STUDY_COMMANDS[command]
    out = tmp_path / "o"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    code, err = _run([*argv, "--out", str(out)], capsys)
    assert code == 2 and "--force" in err and marker in err and (out / "notes.txt").exists()
    assert cli.main([*argv, "--out", str(out), "--force"]) in (0, 1)  # 1: a run ended early
    assert (out / marker).is_file() and not (out / "notes.txt").exists()
    (out / "stale.png").write_text("a figure of an earlier output")

    def killed(*args, **kwargs):
        raise RuntimeError("killed midway")

    with monkeypatch.context() as m:  # the tables are written last: a failure there is a failure midway
        m.setattr("aerobalance.tables.markdown", killed)
        assert cli.main([*argv, "--out", str(out)]) == 1
    assert (out / "stale.png").exists() and (out / marker).is_file()  # the earlier output, untouched
    assert [p.name for p in tmp_path.iterdir()] == ["o"]  # no partial folder left
    assert cli.main([*argv, "--out", str(out)]) in (0, 1)
    assert not (out / "stale.png").exists()  # replaced as a whole


def test_reproduce_stages_its_report(tmp_path, monkeypatch, capsys):
    def half_a_report(out_dir, **kwargs):
        (out_dir / "index.html").write_text("<p>half")
        raise RuntimeError("killed midway")

    monkeypatch.setattr("aerobalance.report.reproduce", half_a_report)
    assert cli.main(["reproduce", "--out", str(tmp_path / "o"), "--no-progress"]) == 1
    assert list(tmp_path.iterdir()) == []


def test_sigkill_leaves_no_file_that_looks_complete(tmp_path):
    """Kill a run while it writes: --out holds nothing or the whole run, never a part of it."""
    out = tmp_path / "o"
    cmd = [
        sys.executable,
        "-m",
        "aerobalance.cli",
        "run",
        "initial-2r",
        "--out",
        str(out),
        "--no-plots",
        "--format",
        "csv,npz",
    ]
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None and not list(tmp_path.glob(".o.partial-*/*.csv")):
        time.sleep(0.002)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(30)
    assert proc.returncode == -signal.SIGKILL, "the run ended before it could be killed"
    assert not out.exists()
    assert list(tmp_path.glob(".o.partial-*"))  # the staged folder, hidden; the next run removes it
    # a 0.1 s figure-eight spins the joints past their 2 rad/s: accepted, this test is about the folder
    argv = ["run", "initial-2r", "--duration", "0.1", "--out", str(out), "--no-plots", "--allow-violations"]
    assert cli.main(argv) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]


def test_summary_json_is_strict_json_with_null_for_non_finite_values():
    text = strict_json({"termination": "non-finite", "max_abs_roll": math.nan, "joint_range": {"q1": [0.0, math.inf]}})
    d = json.loads(text, parse_constant=lambda c: pytest.fail(f"{c} in strict JSON"))
    assert d["max_abs_roll"] is None and d["joint_range"]["q1"] == [0.0, None]
    assert d["non_finite"] == ["max_abs_roll", "joint_range.q1[1]"]


@pytest.mark.parametrize(
    "name, folder",
    [
        ("../../x", "out/x"),
        ("/etc/cron.d/x", "out/etc/cron.d/x"),
        ("pick/initial-2r", "out/pick/initial-2r"),
        ("a b:c", "out/a_b_c"),
        ("..", "out/unnamed"),
    ],
)
def test_folders_derived_from_a_name_stay_under_out(name, folder):
    assert default_folder(name) == Path(folder)


def test_a_run_named_to_escape_writes_under_out(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = _scenario_file(tmp_path, lambda d: d.update(name="../../escaped"))
    assert cli.main(["run", str(path), "--no-plots"]) == 0
    assert (tmp_path / "out" / "escaped" / "summary.json").exists()
    assert not (tmp_path.parent / "escaped").exists() and not (tmp_path.parent.parent / "escaped").exists()


# --- sweeps -----------------------------------------------------------------------------------------------
def _sweep_spec(tmp_path, base: str) -> Path:
    path = tmp_path / "spec.toml"
    path.write_text(
        f'base = "{base}"\nduration = 0.05\n[[parameters]]\npath = "controller.roll.kp"\nvalues = [40.0, 41.0]\n'
    )
    return path


@pytest.mark.parametrize("base", ["sub", "notes.txt"])
def test_a_sweep_base_must_be_a_preset_or_scenario_file(tmp_path, base):
    (tmp_path / "sub").mkdir()
    (tmp_path / "notes.txt").write_text("x")
    from aerobalance.sweep import load_spec

    with pytest.raises(ModelError, match=r"^base: must be a preset .* or a scenario \.toml file"):
        load_spec(_sweep_spec(tmp_path, base))


def test_a_sweep_base_resolves_relative_to_the_spec(tmp_path, monkeypatch):
    from aerobalance.sweep import load_spec

    (tmp_path / "specs").mkdir()
    _scenario_file(tmp_path / "specs")
    monkeypatch.chdir(tmp_path)  # elsewhere than the spec
    assert load_spec(_sweep_spec(tmp_path / "specs", "s.toml")).base.name == "initial-2r"


def test_a_second_sweep_into_a_locked_folder_names_the_holder(tmp_path):
    out = tmp_path / "sweep"
    code = (
        "import sys, time; from aerobalance.outputs import FolderLock; "
        "lock = FolderLock(sys.argv[1]); print('held', flush=True); time.sleep(60)"
    )
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    holder = subprocess.Popen([sys.executable, "-c", code, str(out)], stdout=subprocess.PIPE, env=env, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        from aerobalance.sweep import load_spec, run_sweep

        with pytest.raises(ModelError) as exc:
            run_sweep(load_spec(_sweep_spec(tmp_path, "initial-2r")), out, workers=1, progress=False, plots=False)
        msg = str(exc.value)
        assert msg.startswith("--out: must be a folder no other sweep is writing") and "\n" not in msg
        assert f"process {holder.pid} " in msg
        assert not (out / "runs.jsonl").exists()
    finally:
        holder.kill()
        holder.wait()
    FolderLock(out).release()  # the lock died with its holder


def test_the_sweep_record_is_strict_json_lines(tmp_path):
    from aerobalance.sweep import Record

    Record(tmp_path).append([{"run_id": "a", "metrics": {"max_abs_roll_deg": math.nan, "termination": "non-finite"}}])
    line = (tmp_path / "runs.jsonl").read_text().splitlines()[0]
    assert "NaN" not in line and json.loads(line)["metrics"]["max_abs_roll_deg"] is None
