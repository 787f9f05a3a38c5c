"""``aerobalance workspace``: straight-line workspace scans (study §3.4, Fig. 3.10)."""

from __future__ import annotations

import csv
import time
from pathlib import Path

from . import scenario_arg

STUDY_PAIR = ("arm-on-slider", "dynamic-sliding-battery")
SPEEDS = {"slow": ("slow",), "fast": ("fast",), "both": ("slow", "fast")}


def add(sub):
    p = sub.add_parser("workspace", help="workspace scans with straight lines (study §3.4)")
    p.add_argument("scenarios", nargs="*", metavar="PRESET", default=list(STUDY_PAIR),
                   help=f"presets or scenario .toml files (default: {' '.join(STUDY_PAIR)})")
    p.add_argument("--directions", type=int, default=60, help="number of directions (default 60)")
    p.add_argument("--speed", default="both", help="slow, fast or both (default both)")
    p.add_argument("--ee-error", type=float, default=None,
                   help="end-effector tracking error that stops a line, m (default 0.01; 0 = off)")
    p.add_argument("--max-time", type=float, default=None, help="longest line, s (default 30)")
    p.add_argument("--serial", action="store_true", help="run the lines one after the other")
    p.add_argument("--timing", action="store_true",
                   help="warm the compiled code first, so the printed scan time is the warm wall time")
    p.add_argument("--out", default="out/workspace", help="output folder (default out/workspace)")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..model.core import field_error
    from ..plotting.workspace import workspace_figure
    from ..workspace import EE_ERROR, MAX_TIME, scan, workspace_stops
    if args.speed not in SPEEDS:
        raise field_error("--speed", "one of slow, fast, both", args.speed)
    if args.directions < 1:
        raise field_error("--directions", "an integer >= 1", args.directions)
    ee_error = EE_ERROR if args.ee_error is None else (args.ee_error or None)
    max_time = args.max_time or MAX_TIME
    scenarios = [scenario_arg(name) for name in args.scenarios]
    if args.timing:
        for sc in scenarios:
            scan(sc, directions=2, max_time=0.01, parallel=not args.serial, progress=False)
    t0 = time.perf_counter()
    scans = [scan(sc, directions=args.directions, speed=speed, max_time=max_time,
                  stops=workspace_stops(sc, ee_error=ee_error), parallel=not args.serial)
             for sc in scenarios for speed in SPEEDS[args.speed]]
    elapsed = time.perf_counter() - t0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = [row for s in scans for row in s.rows()]
    with open(out / "workspace.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    (out / "workspace.md").write_text(areas_markdown(scans, ee_error, max_time))
    workspace_figure(scans, out / "workspace.png")
    for s in scans:
        print(f"{s.scenario:26s} {s.speed:5s} area {s.area:.4f} m²  " +
              ", ".join(f"{k}: {v}" for k, v in s.counts().items()))
    import numba
    mode = "serially" if args.serial else f"on {numba.get_num_threads()} threads"
    print(f"{len(rows)} lines in {elapsed:.2f} s {mode}{' (warm)' if args.timing else ''}")
    print(f"wrote {out}/workspace.csv, workspace.md, workspace.png")
    return 0


def areas_markdown(scans, ee_error, max_time) -> str:
    """The areas table (Markdown) with the stop-cause counts of every scan."""
    lines = ["# Workspace scans (study §3.4)", "",
             f"Stops: joint position and velocity limits, UAV horizontal translation 0.02 m, "
             f"end-effector error {ee_error if ee_error else 'off'} m, singular task matrix; "
             f"longest line {max_time:g} s.", "",
             "| scenario | speed | lines | enclosed area (m²) | stop causes |", "|---|---|---|---|---|"]
    for s in scans:
        causes = ", ".join(f"{k} ×{v}" for k, v in s.counts().items())
        lines.append(f"| {s.scenario} | {s.speed} | {len(s.lines)} | {s.area:.4f} | {causes} |")
    return "\n".join(lines) + "\n"
