"""``aerobalance view RUN_DIR`` and ``aerobalance render RUN_DIR --out run.mp4``: a run played
back in MuJoCo (:mod:`aerobalance.validation.playback`), on screen or off-screen into a video."""

from __future__ import annotations

from pathlib import Path

from . import number


def add(sub):
    p = sub.add_parser("view", help="play a run folder back in MuJoCo's viewer (needs a display)")
    p.add_argument("run_dir", help="a folder written by aerobalance run")
    p.add_argument("--speed", type=number("×", 0.0, 1000.0, open_low=True), default=1.0, help="playback speed")
    p.set_defaults(func=view)
    q = sub.add_parser("render", help="a run folder played back in MuJoCo, rendered off-screen to MP4")
    q.add_argument("run_dir", help="a folder written by aerobalance run")
    q.add_argument("--out", default=None, help="output .mp4 (default RUN_DIR/mujoco.mp4)")
    q.add_argument("--speed", type=number("×", 0.0, 1000.0, open_low=True), default=1.0, help="playback speed")
    q.add_argument("--fps", type=number("frames/s", 0.0, 240.0, open_low=True), default=30.0, help="frames per second")
    q.set_defaults(func=render)


def view(args) -> int:
    from ..results import Result
    from ..validation.playback import view as play

    play(Result.load(args.run_dir), args.speed)
    return 0


def render(args) -> int:
    from ..results import Result

    try:
        from ..validation.playback import render as draw
    except ImportError as exc:
        raise ValueError(f"render: needs the validation and animation extras ({exc})") from None
    out = Path(args.out) if args.out else Path(args.run_dir, "mujoco.mp4")
    if out.suffix.lower() != ".mp4":
        raise ValueError(f"--out: must end in .mp4, got {out.name!r}")
    path, frames = draw(Result.load(args.run_dir), out, fps=args.fps, speed=args.speed)
    print(f"wrote {path} ({frames} frames at {args.fps:g} frames/s)")
    return 0
