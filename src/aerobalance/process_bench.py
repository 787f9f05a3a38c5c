"""Commands timed as whole processes (``aerobalance bench --process``; issue 22's targets table).

Each command runs as a fresh interpreter, the way a user starts it, several times; the median
wall time counts. ``python -c "import numpy, numba"``, the floor every command that simulates
pays, is timed just before each repetition of each command, so that a command's ratio to it
holds on a machine whose load changes while the benchmark runs. The first run after install is
timed with an empty numba cache (``NUMBA_CACHE_DIR`` set to a new folder for each repetition);
every other command runs after an untimed warm-up, with the cache the installation uses.
:func:`measure` returns plain data (JSON-ready), :func:`markdown` renders it as the README's speed
table.
"""

from __future__ import annotations

import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

CLI = "import sys; from aerobalance.cli import main; sys.exit(main())"  # what the console script runs
PRESET = "initial-2r"


@dataclass(frozen=True)
class Target:
    """One row of the table: ``argv`` after ``aerobalance`` (``{out}``: a fresh output folder)."""

    key: str
    label: str
    argv: tuple[str, ...]
    target_s: float | None = None
    target_mb: float | None = None
    cold: bool = False  # an empty numba cache for each repetition
    reference_ratio: float | None = None  # target as a multiple of the numpy+numba import


TARGETS = (
    Target(
        "compile",
        "first run after install (compile), `run --no-plots`",
        ("run", PRESET, "--no-plots", "--out", "{out}"),
        8.0,
        cold=True,
    ),
    Target(
        "run",
        "cached `run --no-plots`, whole process",
        ("run", PRESET, "--no-plots", "--out", "{out}"),
        0.8,
        reference_ratio=1.5,
    ),
    Target("run_figures", "cached `run` with its figure set", ("run", PRESET, "--out", "{out}"), 2.0),
    Target("list", "`list`", ("list",), 0.3),
    Target("help", "`--help`", ("--help",), 0.3),
    Target("reproduce", "`reproduce`, warm", ("reproduce", "--no-progress", "--out", "{out}"), 25.0, 50.0),
)
REFERENCE = ("-c", "import numpy, numba")


def machine() -> dict:
    """What the figures were measured on."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next(line.split(":", 1)[1].strip() for line in fh if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    import numba
    import numpy

    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "load_average_1min": round(os.getloadavg()[0], 2),
        "system": f"{platform.system()} {platform.release()}",
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "numba": numba.__version__,
    }


def _folder_mb(path: Path) -> float:
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file()) / 1e6 if path.exists() else 0.0


def _time(args: list[str], env: dict) -> float:
    t0 = time.perf_counter()
    done = subprocess.run(
        [sys.executable, *args], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    elapsed = time.perf_counter() - t0
    if done.returncode not in (0, 1):  # 1: a run that ended early, still a timed command
        raise RuntimeError(f"{' '.join(args)} failed ({done.returncode}): {done.stderr.strip().splitlines()[-1:]}")
    return elapsed


def time_target(target: Target, repeat: int, work: Path) -> dict:
    """Median wall time of ``repeat`` whole-process runs of one target (and the MB it writes),
    each just after a run of the reference."""
    runs, reference, megabytes = [], [], 0.0
    for i in range(repeat + (0 if target.cold else 1)):
        out = work / f"{target.key}-{i}"
        env = dict(os.environ)
        if target.cold:
            env["NUMBA_CACHE_DIR"] = str(work / f"numba-cache-{i}")
        before = _time(list(REFERENCE), dict(os.environ))
        seconds = _time(["-c", CLI, *(a.format(out=out) for a in target.argv)], env)
        if target.cold or i > 0:  # the first cached repetition only warms the cache and the OS
            runs.append(seconds)
            reference.append(before)
            megabytes = _folder_mb(out)
    median, ref = statistics.median(runs), statistics.median(reference)
    return {
        "label": target.label,
        "argv": list(target.argv),
        "runs_s": runs,
        "median_s": median,
        "reference_runs_s": reference,
        "reference_s": ref,
        "reference_ratio": median / ref,
        "written_mb": megabytes,
        "target_s": target.target_s,
        "target_mb": target.target_mb,
        "reference_ratio_target": target.reference_ratio,
    }


def measure(keys=None, repeat: int = 5, progress=print) -> dict:
    """Time the reference and each target (all, or those named in ``keys``); JSON-ready."""
    chosen = [t for t in TARGETS if keys is None or t.key in keys]
    unknown = set(keys or ()) - {t.key for t in TARGETS}
    if unknown:
        raise ValueError(
            f"--only: must name targets among {', '.join(t.key for t in TARGETS)}, got {', '.join(sorted(unknown))}"
        )
    result = {"machine": machine(), "repeat": repeat, "targets": {}}
    with tempfile.TemporaryDirectory(prefix="aerobalance-bench-") as tmp:
        for target in chosen:
            row = time_target(target, repeat, Path(tmp))
            result["targets"][target.key] = row
            progress(
                f"{target.key}: {row['median_s']:.2f} s (median of {repeat}; the import alongside "
                f"{row['reference_s']:.2f} s), {row['written_mb']:.1f} MB"
            )
    every = [s for row in result["targets"].values() for s in row["reference_runs_s"]]
    result["reference"] = {
        "label": 'python -c "import numpy, numba"',
        "runs_s": every,
        "median_s": statistics.median(every) if every else None,
    }
    return result


def _target_text(row: dict) -> str:
    parts = [f"≤ {row['target_s']:g} s"] if row.get("target_s") else []
    if row.get("reference_ratio_target"):
        parts.append(f"≤ {row['reference_ratio_target']:g}× the import")
    if row.get("target_mb"):
        parts.append(f"≤ {row['target_mb']:g} MB written")
    return ", ".join(parts)


def markdown(result: dict) -> str:
    """The measured table (Markdown) with the machine it was measured on."""
    m = result["machine"]
    ref = result["reference"]
    lines = [
        f"Whole-process wall times, median of {result['repeat']} runs (`aerobalance bench --process`) on "
        f"{m['cores']} cores of {m['cpu']} ({m['system']}, Python {m['python']}, numba {m['numba']}; "
        f"1-min load {m['load_average_1min']:g} at the start). `{ref['label']}`, timed before each run "
        f"of each command, takes {ref['median_s']:.2f} s (median).",
        "",
        "| command | median (s) | × the import | written (MB) | target |",
        "|---|---|---|---|---|",
    ]
    for row in result["targets"].values():
        lines.append(
            f"| {row['label']} | {row['median_s']:.2f} | {row['reference_ratio']:.2f} | "
            f"{row['written_mb']:.1f} | {_target_text(row)} |"
        )
    return "\n".join(lines) + "\n"
