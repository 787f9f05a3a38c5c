"""``aerobalance animate RUN_DIR [--out run.mp4|run.gif|run.html] [--speed 1.0] [--fps 30]``."""

from __future__ import annotations

from pathlib import Path

from . import number


def add(sub):
    p = sub.add_parser("animate", help="the UAM of a run folder moving in time, as MP4, GIF or HTML (time slider)")
    p.add_argument("run_dir", help="a folder written by aerobalance run")
    p.add_argument(
        "--out", default=None, help="output .mp4 (needs the animation extra), .gif or .html (default RUN_DIR/run.gif)"
    )
    p.add_argument(
        "--speed",
        type=number("×", 0.0, 1000.0, open_low=True),
        default=1.0,
        help="playback speed (default 1: real time)",
    )
    p.add_argument(
        "--fps", type=number("frames/s", 0.0, 240.0, open_low=True), default=30.0, help="frames per second (default 30)"
    )
    p.set_defaults(func=run)


def run(args) -> int:
    from ..plotting.animation import animate
    from ..results import Result

    result = Result.load(args.run_dir)
    out = Path(args.out) if args.out else Path(args.run_dir, "run.gif")
    path, frames = animate(result, out, fps=args.fps, speed=args.speed)
    print(f"wrote {path} ({frames} frames, {frames / args.fps:.1f} s at {args.fps:g} frames/s)")
    return 0
