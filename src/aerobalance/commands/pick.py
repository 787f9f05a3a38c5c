"""``aerobalance pick [CONFIG…] [--out DIR]``: the load-picking comparison of study §5.3."""

from __future__ import annotations

from pathlib import Path


def add(sub):
    p = sub.add_parser("pick", help="load picking (study §5): run the configurations, write figures and a table")
    p.add_argument(
        "configs",
        nargs="*",
        metavar="CONFIG",
        help="configurations (default: every pick/ preset of `aerobalance list`); 'x' or 'pick/x'",
    )
    p.add_argument("--out", default="out/pick", help="output folder (default out/pick)")
    p.add_argument("--no-run-figures", action="store_true", help="skip each run's own figure set")
    p.set_defaults(func=pick)


def pick(args) -> int:
    from .. import plotting
    from ..payload import PICK_CONFIGS, pick_table, run_picks
    from ..plotting.payload import save_pick_figures
    from ..tables import write_table

    out = Path(args.out)
    results = run_picks(args.configs or PICK_CONFIGS)
    for r in results:
        run_dir = out / r.scenario.name.removeprefix("pick/")
        r.save(run_dir)
        if hasattr(plotting, "figure_set") and not args.no_run_figures:
            r.plot(run_dir)
        print(r.line())
    rows = pick_table(results)
    write_table(rows, out, "pick")
    for path in save_pick_figures(results, out):
        print(f"wrote {path}")
    print((out / "pick.md").read_text(), end="")
    print(f"wrote {out}/")
    return 0
