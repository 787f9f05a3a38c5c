"""``aerobalance reproduce``: every experiment of the study, one HTML report."""

from __future__ import annotations

from . import add_force


def add(sub):
    p = sub.add_parser("reproduce", help="run the whole study and write DIR/index.html and DIR/summary.md")
    p.add_argument("--out", default="out/reproduce", help="output folder")
    p.add_argument("--quick", action="store_true", help="a reduced set for a first look")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_force(p)
    p.set_defaults(func=reproduce)


def reproduce(args) -> int:
    from ..outputs import staged_folder
    from ..report import reproduce as run

    with staged_folder(args.out, force=args.force, marker="reproduce.json") as partial:
        info = run(partial, quick=args.quick, show_progress=not args.no_progress)
    c = info["claims"]
    print(
        f"claims: {c['reproduced']} reproduced, {c['not reproduced']} not reproduced, "
        f"{c['not applicable']} not applicable; {info['wall_time_s']:.1f} s"
    )
    print(f"wrote {args.out}/index.html and {args.out}/summary.md")
    return 0
