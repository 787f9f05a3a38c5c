"""Tests of design sweeps (issue 9): expansion, applying parameters, bad specs, the batch kernel,
failed runs, local vs Ray, and resuming after SIGKILL.

Runs are short (1–3 s of the sliding-battery figure-eight) so the file stays fast; the 19 s
benchmark is ``examples/sweeps/benchmark_1000.toml``, not a test.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

import aerobalance as ab
from aerobalance import cli, sweep
from aerobalance.model import ModelError
from aerobalance.simulate import compile_scenario, run_batch, run_compiled, solve_start

RS = "model.bodies.battery.joint.origin[1]"
MASS = "model.bodies.battery.mass"
KP = "controller.roll.kp"


def _spec(tmp_path, text: str, name="s") -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


def _load(tmp_path, body: str, head='base = "sliding-battery"\nduration = 2\n'):
    return sweep.load_spec(_spec(tmp_path, head + body))


def _table_csv(folder: Path) -> str:
    return (folder / "results.csv").read_text()


def _run_lines(folder: Path) -> list[dict]:
    return [x for x in sweep.Record(folder).lines() if "run_id" in x]


# --- expansion -------------------------------------------------------------------------------------


def test_grid_is_the_cartesian_product_first_parameter_slowest(tmp_path):
    spec = _load(
        tmp_path,
        f'[[parameters]]\npath = "{MASS}"\nvalues = [1.0, 2.0, 3.0]\n'
        f'[[parameters]]\npath = "{KP}"\nvalues = [30, 40]\n',
    )
    got = [(r.values[MASS], r.values[KP]) for r in spec.runs()]
    assert got == [(1.0, 30.0), (1.0, 40.0), (2.0, 30.0), (2.0, 40.0), (3.0, 30.0), (3.0, 40.0)]
    assert [r.index for r in spec.runs()] == list(range(6))


def test_zip_pairs_values_and_needs_equal_lengths(tmp_path):
    body = f'mode = "zip"\n[[parameters]]\npath = "{MASS}"\nvalues = [1.0, 2.0, 3.0]\n'
    spec = _load(tmp_path, body + f'[[parameters]]\npath = "{KP}"\nvalues = [30, 40, 50]\n')
    assert [(r.values[MASS], r.values[KP]) for r in spec.runs()] == [(1.0, 30.0), (2.0, 40.0), (3.0, 50.0)]
    with pytest.raises(ModelError, match=r"^mode: .*zip"):
        _load(tmp_path, body + f'[[parameters]]\npath = "{KP}"\nvalues = [30, 40]\n')


def test_range_is_linspace_and_random_is_seeded_uniform(tmp_path):
    spec = _load(
        tmp_path,
        f'[[parameters]]\npath = "{RS}"\nrange = {{start = 0.06, stop = -0.06, num = 7}}\n'
        f'[[parameters]]\npath = "{MASS}"\nrandom = {{low = 1.0, high = 3.0, n = 5, seed = 7}}\n',
    )
    rs, mass = spec.parameters
    assert rs.values == tuple(np.linspace(0.06, -0.06, 7)) and rs.values[0] == 0.06 and rs.values[-1] == -0.06
    assert mass.values == tuple(np.random.default_rng(7).uniform(1.0, 3.0, 5))
    assert all(1.0 <= v < 3.0 for v in mass.values) and len(set(mass.values)) == 5
    assert len(spec.runs()) == 35


def test_run_ids_hash_values_and_base(tmp_path):
    body = f'[[parameters]]\npath = "{KP}"\nvalues = [30, 40]\n'
    a = _load(tmp_path, body).runs()
    b = _load(tmp_path, body).runs()
    c = _load(tmp_path, body, head='base = "sliding-battery"\nduration = 3\n').runs()
    assert [r.run_id for r in a] == [r.run_id for r in b]  # stable across loads
    assert len({r.run_id for r in a + c}) == 4  # differ by value and by base scenario


def test_parameters_are_applied_to_the_scenario_and_validated(tmp_path):
    spec = _load(tmp_path, f'[[parameters]]\npath = "{RS}"\nvalues = [-0.05]\n')
    s = spec.scenario({RS: -0.05, KP: 55.0, MASS: 2.5})
    assert s.model.body("battery").joint.origin == (0.0, -0.05)
    assert s.controller.roll.kp == 55.0 and s.model.body("battery").mass == 2.5
    assert spec.base.model.body("battery").mass == 2.0  # the base is untouched
    with pytest.raises(ModelError, match=r"^model\.bodies\.battery\.mass: must be >= 0, got -1"):
        spec.scenario({MASS: -1.0})


# --- bad specs: one line naming the field ----------------------------------------------------------


@pytest.mark.parametrize(
    "body, field, words",
    [
        (
            '[[parameters]]\npath = "model.bodies.batery.mass"\nvalues = [1.0]\n',
            "parameters[0].path",
            ["batery", "nearest: battery"],
        ),
        ('[[parameters]]\npath = "controller.rol.kp"\nvalues = [1.0]\n', "parameters[0].path", ["nearest: roll"]),
        (f'[[parameters]]\npath = "{RS[:-3]}[2]"\nvalues = [1.0]\n', "parameters[0].path", ["2 items"]),
        (
            f'[[parameters]]\npath = "{MASS}"\nrange = {{start = 1, stop = 2, num = 0}}\n',
            "parameters[0].range.num",
            ["empty"],
        ),
        (
            f'[[parameters]]\npath = "{MASS}"\nrange = {{start = 1, stop = 2, num = -3}}\n',
            "parameters[0].range.num",
            [">= 1"],
        ),
        (f'[[parameters]]\npath = "{MASS}"\nrange = {{start = 1, stop = 2}}\n', "parameters[0].range.num", []),
        (f'[[parameters]]\npath = "{MASS}"\nvalues = []\n', "parameters[0].values", ["non-empty"]),
        (f'[[parameters]]\npath = "{MASS}"\nvalues = [1.0, "heavy"]\n', "parameters[0].values[1]", ["a number"]),
        (
            '[[parameters]]\npath = "solver.method"\nrange = {start = 1, stop = 2, num = 3}\n',
            "parameters[0].range",
            ["a string"],
        ),
        (
            f'[[parameters]]\npath = "{MASS}"\nrandom = {{low = 2, high = 1, n = 3, seed = 0}}\n',
            "parameters[0].random",
            ["low < high"],
        ),
        (
            f'[[parameters]]\npath = "{MASS}"\nvalues = [1.0]\nrange = {{start = 1, stop = 2, num = 2}}\n',
            "parameters[0]",
            ["exactly one"],
        ),
        ('[[parameters]]\npath = "model.bodies"\nvalues = [1.0]\n', "parameters[0].path", ["not a table"]),
        (
            f'metrics = ["max_rol_deg"]\n[[parameters]]\npath = "{MASS}"\nvalues = [1.0]\n',
            "metrics[0]",
            ["nearest: max_abs_roll_deg"],
        ),
        (f'mode = "star"\n[[parameters]]\npath = "{MASS}"\nvalues = [1.0]\n', "mode", ["grid"]),
        ("parameter = 1\n", "sweep.parameter", []),
        ("", "parameters", ["[[parameters]]"]),
    ],
)
def test_bad_specs_give_one_line_naming_the_field(tmp_path, body, field, words):
    with pytest.raises(ModelError) as err:
        _load(tmp_path, body)
    msg = str(err.value)
    assert msg.startswith(f"{field}: must be ") and "\n" not in msg
    for w in words:
        assert w in msg


def test_bad_base_and_the_cli_line(tmp_path, capsys):
    with pytest.raises(ModelError, match=r"^base: .*existing scenario file"):
        sweep.load_spec(_spec(tmp_path, f'base = "nope.toml"\n[[parameters]]\npath = "{KP}"\nvalues = [1.0]\n'))
    path = _spec(tmp_path, f'base = "sliding-battery"\n[[parameters]]\npath = "{KP}x"\nvalues = [1.0]\n')
    assert cli.main(["sweep", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("aerobalance sweep: error: parameters[0].path:") and "\n" not in err
    assert "nearest: kp" in err
    good = _spec(tmp_path, f'base = "sliding-battery"\n[[parameters]]\npath = "{KP}"\nvalues = [1.0]\n', "good")
    assert cli.main(["sweep", str(good), "--out", str(tmp_path / "o"), "--workers", "0"]) == 2
    assert capsys.readouterr().err.strip() == "aerobalance sweep: error: workers: must be >= 1, got 0"


# --- the batch kernel and the per-run path --------------------------------------------------------


def test_batch_kernel_matches_single_runs_bit_for_bit():
    """``simulate.run_batch`` (the workspace scan's path: runs in parallel threads) on runs that
    differ in battery mass, rail height, roll gain and length gives each run's log exactly."""
    base = ab.preset("sliding-battery", duration=2.0).to_dict()
    values = [{MASS: 1.5}, {RS: -0.05, KP: 60.0}, {"trajectory.period": 1.5}]
    compiled = []
    for v in values:
        s = sweep.build_scenario(base, v)
        compiled.append(compile_scenario(s, solve_start(s)))
    assert len({c.ipar[0] for c in compiled}) == 2 and len({tuple(c.cm.mass) for c in compiled}) == 2
    for c, (data, cause, detail, cond) in zip(compiled, run_batch(compiled)):
        ref, rcause, rdetail, rcond = run_compiled(c)
        assert data.shape == ref.shape and np.array_equal(data, ref)
        assert (cause, detail, cond) == (rcause, rdetail, rcond)


@pytest.mark.parametrize("metrics", [sweep.DEFAULT_METRICS, ("max_abs_net_moment", "joint_range.qc[1]")])
def test_chunk_records_are_the_runs_own_summaries(metrics):
    """Every metric of a chunk (one reused log buffer, inverse dynamics only when a metric needs
    it) equals ``simulate(scenario).summary`` of that run, bit for bit."""
    spec = sweep.spec_from_dict(
        {
            "base": "sliding-battery",
            "duration": 1,
            "metrics": list(metrics),
            "parameters": [{"path": MASS, "values": [1.5, 2.5]}, {"path": "trajectory.period", "values": [1.0, 0.5]}],
        }
    )
    runs = [(r.index, r.run_id, r.values) for r in spec.runs()]
    records = sweep.run_chunk(spec.base_dict, runs, spec.metrics)
    for (_, _, values), rec in zip(runs, records):
        own = sweep.flatten(ab.simulate(spec.scenario(values)).summary)
        assert rec["metrics"] == {m: own[m] for m in spec.metrics}
    assert len({rec["metrics"][spec.metrics[0]] for rec in records}) == 4


@pytest.mark.parametrize("name", ["sliding-battery", "reaction-wheel", "dynamic-sliding-battery"])
def test_skipping_inverse_dynamics_changes_only_its_columns(name):
    """Without inverse dynamics the state is the same bit for bit; only the reaction and torque
    columns are NaN, except for the laws that read a reaction moment (they keep it)."""
    from aerobalance.kernel import COLUMNS, DYNAMICS_COLUMNS, NCOL

    scenario = ab.preset(name, duration=1.0)
    q0 = solve_start(scenario)
    full = run_compiled(compile_scenario(scenario, q0))[0]
    lean = run_compiled(compile_scenario(scenario, q0, inverse_dynamics=False))[0]
    n = scenario.model.n_joints
    skipped = [COLUMNS.index(c) for c in DYNAMICS_COLUMNS] + list(range(NCOL + 3 * n, NCOL + 4 * n))
    kept = [j for j in range(full.shape[1]) if j not in skipped]
    assert np.array_equal(full[:, kept], lean[:, kept])
    if name == "sliding-battery":
        assert np.isnan(lean[:, skipped]).all() and np.isfinite(full[:, skipped]).all()
    else:
        assert np.array_equal(full, lean)


def test_column_statistics_match_numpy():
    """``kernel.column_stats_k`` (the summary's one pass) against numpy's reductions; a NaN
    poisons its column only."""
    from aerobalance.kernel import column_stats_k

    data = np.random.default_rng(3).normal(size=(501, 7))
    data[40, 5] = np.nan
    stats = np.zeros((4, 7))
    column_stats_k(data, stats)
    good = [0, 1, 2, 3, 4, 6]
    np.testing.assert_array_equal(stats[0, good], data[:, good].min(0))
    np.testing.assert_array_equal(stats[1, good], data[:, good].max(0))
    np.testing.assert_allclose(stats[2, good], (data[:, good] ** 2).sum(0), rtol=1e-13)
    np.testing.assert_array_equal(stats[3, good], np.abs(data[1:, good]).max(0))
    assert np.isnan(stats[:, 5]).all()


def test_failed_and_diverged_runs_are_recorded_and_do_not_stop_the_sweep(tmp_path):
    """Mass −1 fails validation (termination 'error', the message names the field); a negative
    roll gain destabilises the UAV (it crashes); the other runs complete."""
    spec = _load(
        tmp_path,
        f'mode = "zip"\n[[parameters]]\npath = "{MASS}"\nvalues = [-1.0, 2.0, 2.0]\n'
        f'[[parameters]]\npath = "{KP}"\nvalues = [40.0, -400.0, 40.0]\n',
    )
    done = sweep.run_sweep(spec, tmp_path / "out", workers=1, progress=False, plots=False)
    t = done.table
    assert t["termination"][0] == "error" and t["error"][0].startswith("model.bodies.battery.mass: must be")
    assert t["max_abs_roll_deg"][0] is None
    assert t["termination"][1] not in ("completed", "error") and t["max_abs_roll_deg"][1] > 1.0
    assert t["termination"][2] == "completed" and t["error"][2] == ""
    assert done.failed == 1 and done.computed == 3


# --- executors and outputs ---------------------------------------------------------------------------

SMALL = (
    f'base = "sliding-battery"\nduration = 1\n[[parameters]]\npath = "{RS}"\nvalues = [0.03, -0.03]\n'
    f'[[parameters]]\npath = "{MASS}"\nvalues = [1.5, 2.5]\n'
)


@pytest.fixture(scope="module")
def local_small(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("local")
    path = _spec(tmp, SMALL)
    assert (
        cli.main(["sweep", str(path), "--out", str(tmp / "out"), "--workers", "1", "--chunk", "1", "--no-progress"])
        == 0
    )
    return tmp / "out"


def test_local_sweep_writes_tables_figures_and_record(local_small):
    csv_text = _table_csv(local_small)
    header = csv_text.splitlines()[0].split(",")
    assert header == [
        "run_id",
        RS,
        MASS,
        "max_abs_roll_deg",
        "max_abs_dx",
        "max_abs_dy",
        "ee_max_error",
        "termination",
        "error",
    ]
    table = pq.read_table(local_small / "results.parquet").to_pydict()
    assert table[RS] == [0.03, 0.03, -0.03, -0.03] and table["termination"] == ["completed"] * 4
    rows = [line.split(",") for line in csv_text.splitlines()[1:]]
    assert [float(r[3]) for r in rows] == table["max_abs_roll_deg"]  # CSV floats are exact
    figures = sorted(p.name for p in (local_small / "figures").glob("*.png"))
    assert figures == ["ee_max_error.png", "max_abs_dx.png", "max_abs_dy.png", "max_abs_roll_deg.png"]
    # the same runs one at a time through simulate(): the sweep adds nothing and loses nothing
    spec = sweep.load_spec(local_small.parent / "s.toml")
    for run, roll in zip(spec.runs(), table["max_abs_roll_deg"]):
        assert ab.simulate(spec.scenario(run.values)).summary["max_abs_roll_deg"] == roll


def test_local_and_ray_give_identical_tables(local_small, tmp_path):
    pytest.importorskip("ray", reason="ray is not installed (pip install 'aerobalance[sweep]')")
    path = _spec(tmp_path, SMALL)
    assert (
        cli.main(
            [
                "sweep",
                str(path),
                "--out",
                str(tmp_path / "ray"),
                "--executor",
                "ray",
                "--workers",
                "2",
                "--chunk",
                "1",
                "--no-progress",
                "--no-plots",
            ]
        )
        == 0
    )
    assert _table_csv(tmp_path / "ray") == _table_csv(local_small)
    assert pq.read_table(tmp_path / "ray" / "results.parquet").equals(pq.read_table(local_small / "results.parquet"))


# in a fresh interpreter: forking this test process, whose earlier tests left threads running (a
# vector environment's, Ray's), can deadlock a child, which is why the sweep forks only without them
POOL = """
import sys
from pathlib import Path
from aerobalance import sweep
sweep.executors._start_method = lambda: sys.argv[1]
spec = sweep.load_spec(Path(sys.argv[2]))
sweep.run_sweep(spec, Path(sys.argv[3]), workers=2, chunk_size=1, progress=False, plots=False)
"""


@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_forked_and_spawned_pools_give_the_in_process_table(local_small, tmp_path, method):
    """Two workers, started either way (fork where safe, else spawn), give the one-process table."""
    if method not in __import__("multiprocessing").get_all_start_methods():
        pytest.skip(f"no {method} here")
    spec = _spec(tmp_path, SMALL)
    subprocess.run([sys.executable, "-c", POOL, method, str(spec), str(tmp_path / method)], check=True, timeout=600)
    assert _table_csv(tmp_path / method) == _table_csv(local_small)


def test_pool_forks_only_from_a_process_without_threads():
    """A fresh process forks its pool; while another thread runs it spawns."""
    code = (
        "import threading; from aerobalance.sweep import executors; print(executors._start_method()); "
        "e = threading.Event(); th = threading.Thread(target=e.wait); th.start(); "
        "print(executors._start_method()); e.set(); th.join()"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["fork", "spawn"]


# --- resuming ------------------------------------------------------------------------------------------


def test_sigkill_then_rerun_completes_without_computing_a_run_twice(tmp_path):
    """SIGKILL the CLI after some runs are recorded; a torn last line is added as if the kill had
    hit a write; the rerun computes exactly the missing runs and the table is complete."""
    n = 160
    path = _spec(
        tmp_path,
        f'base = "sliding-battery"\nduration = 3\n[[parameters]]\npath = "{KP}"\n'
        f"range = {{start = 30.0, stop = 50.0, num = {n}}}\n",
    )
    out = tmp_path / "out"
    record = out / sweep.RECORD
    cmd = [
        sys.executable,
        "-m",
        "aerobalance.cli",
        "sweep",
        str(path),
        "--out",
        str(out),
        "--workers",
        "2",
        "--chunk",
        "2",
        "--no-progress",
        "--no-plots",
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if record.exists() and len(_run_lines(out)) >= 6:
            break
        time.sleep(0.005)
    assert proc.poll() is None, "the sweep ended before it could be killed: make its runs longer"
    os.kill(proc.pid, signal.SIGKILL)
    assert proc.wait(30) == -signal.SIGKILL
    first = _run_lines(out)
    assert 6 <= len(first) < n
    with open(record, "a") as fh:
        fh.write('{"run_id": "torn')
    assert cli.main(["sweep", str(path), "--out", str(out), "--workers", "1", "--no-progress", "--no-plots"]) == 0
    lines = _run_lines(out)
    ids = [x["run_id"] for x in lines]
    assert len(ids) == len(set(ids)) == n  # every run recorded once: none computed twice
    by_invocation = [sum(x["invocation"] == k for x in lines) for k in (1, 2)]
    assert by_invocation == [len(first), n - len(first)]
    starts = [x for x in sweep.Record(out).lines() if x.get("event") == "start"]
    assert [(s["invocation"], s["pending"]) for s in starts] == [(1, n), (2, n - len(first))]
    spec = sweep.load_spec(path)
    csv_rows = _table_csv(out).splitlines()[1:]
    assert [r.split(",")[0] for r in csv_rows] == [r.run_id for r in spec.runs()]
    assert all(r.endswith(",completed,") for r in csv_rows)
    # a third run finds everything recorded
    done = sweep.run_sweep(spec, out, workers=1, progress=False, plots=False)
    assert done.computed == 0 and len(done.table["run_id"]) == n
