"""``aerobalance rs-study [--duration S] [--out DIR]``: the study's r_s study (§2.2, R4)."""

from __future__ import annotations

from pathlib import Path

from . import add_force, seconds


def add(sub):
    p = sub.add_parser("rs-study", help="static sliding battery: max roll and drift against the rail height r_s")
    p.add_argument("--duration", type=seconds(), default=19.0, help="figure-eight period / run length, s (default 19)")
    p.add_argument("--out", default="out/rs-study", help="folder for rs_study.csv, rs_study.md, rs_study.png")
    p.add_argument("--no-plots", action="store_true", help="skip rs_study.png")
    add_force(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from ..model.core import field_error
    from ..outputs import staged_folder
    from ..studies import RS_COLUMNS, rs_study
    from ..tables import markdown, write_table

    if not args.duration > 0:
        raise field_error("--duration", "> 0 s", args.duration)
    out = Path(args.out)
    with staged_folder(out, force=args.force, marker="rs_study.md") as partial:
        rows = rs_study(duration=args.duration)
        falls = all(r["roll_ratio_prev"] > 1 for r in rows[1:])
        verdict = (
            f"sliding-battery, {args.duration:g} s: max |roll| "
            f"{'falls monotonically' if falls else 'does NOT fall monotonically'} as r_s decreases (study R4).\n"
        )
        if not args.no_plots:
            from ..plotting.studies import rs_figure

            rs_figure(rows, partial / "rs_study.png")
        write_table(rows, partial, "rs_study", RS_COLUMNS, preamble=verdict + "\n")
    print(markdown(rows, RS_COLUMNS), end="")
    print(verdict, end="")
    print(f"wrote {out}/")
    return 0 if all(r["termination"] == "completed" for r in rows) else 1
