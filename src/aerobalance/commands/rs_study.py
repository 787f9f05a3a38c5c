"""``aerobalance rs-study [--duration S] [--out DIR]``: the study's r_s study (§2.2, R4)."""

from __future__ import annotations

from pathlib import Path

from . import seconds


def add(sub):
    p = sub.add_parser("rs-study", help="static sliding battery: max roll and drift against the rail height r_s")
    p.add_argument("--duration", type=seconds(), default=19.0, help="figure-eight period / run length, s (default 19)")
    p.add_argument("--out", default="out/rs-study", help="folder for rs_study.csv, rs_study.md, rs_study.png")
    p.add_argument("--no-plots", action="store_true", help="skip rs_study.png")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..model.core import field_error
    from ..studies import RS_COLUMNS, rs_study
    from ..tables import markdown, write_table

    if not args.duration > 0:
        raise field_error("--duration", "> 0 s", args.duration)
    rows = rs_study(duration=args.duration)
    out = Path(args.out)
    falls = all(r["roll_ratio_prev"] > 1 for r in rows[1:])
    verdict = (
        f"sliding-battery, {args.duration:g} s: max |roll| "
        f"{'falls monotonically' if falls else 'does NOT fall monotonically'} as r_s decreases (study R4).\n"
    )
    write_table(rows, out, "rs_study", RS_COLUMNS, preamble=verdict + "\n")
    if not args.no_plots:
        from ..plotting.studies import rs_figure

        rs_figure(rows, out / "rs_study.png")
    print(markdown(rows, RS_COLUMNS), end="")
    print(verdict, end="")
    print(f"wrote {out}/")
    return 0 if all(r["termination"] == "completed" for r in rows) else 1
