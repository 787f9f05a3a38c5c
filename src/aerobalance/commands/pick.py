"""``aerobalance pick [CONFIG…] [--out DIR]``: the load-picking comparison of study §5.3."""

from __future__ import annotations

from pathlib import Path

from . import add_force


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
    add_force(p)
    p.set_defaults(func=pick)


def pick(args) -> int:
    from ..outputs import staged_folder
    from ..payload import PICK_CONFIGS, pick_table, run_picks
    from ..plotting.payload import save_pick_figures
    from ..tables import markdown, write_table

    out = Path(args.out)
    with staged_folder(out, force=args.force, marker="pick.md") as partial:
        results = run_picks(args.configs or PICK_CONFIGS)
        for r in results:
            run_dir = r.save(partial / r.scenario.name.removeprefix("pick/"))
            if not args.no_run_figures:
                r.plot(run_dir)
            print(r.line())
        rows = pick_table(results)
        save_pick_figures(results, partial)
        write_table(rows, partial, "pick")
    print(markdown(rows), end="")
    print(f"wrote {out}/")
    return 0
