"""``aerobalance optimize SPEC.toml [--out DIR]``: design optimisation (see :mod:`aerobalance.optimize`)."""

from __future__ import annotations

from pathlib import Path


def add(sub):
    p = sub.add_parser("optimize", help="search a design (any scenario fields) for objectives under constraints")
    p.add_argument("spec", metavar="SPEC.toml", help="the optimisation spec (docs/optimize.md)")
    p.add_argument("--out", default=None, help="output folder (default out/optimize/<name>); rerun to continue")
    p.add_argument("--executor", default="local", help="local (processes, default) or ray")
    p.add_argument("--workers", type=int, default=None, help="processes or Ray CPUs (default: all cores)")
    p.add_argument("--address", default=None, help="Ray cluster address (default: a local Ray)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..optimize import load_spec, optimize, trial_rows
    from ..outputs import default_folder, write_file_atomic
    from ..plotting.optimize import design_figure
    from ..tables import markdown, write_csv

    spec = load_spec(args.spec)
    out = Path(args.out) if args.out else default_folder(spec.name, "optimize")
    outcome = optimize(spec, out, args.executor, args.workers, args.address, progress=not args.no_progress)
    rows = trial_rows(outcome)
    write_csv(rows, out / "trials.csv")
    design_figure(outcome, out / "design.png")
    chosen = [r for r in rows if r["chosen"] or r["trial"] == "base"]
    text = f"# {spec.name}: the chosen design against the base scenario\n\n" + markdown(chosen)
    if not outcome.chosen:
        text += "\nNo trial met every constraint: no design is chosen.\n"
    write_file_atomic(out / "design.md", text)
    print(text, end="")
    print(f"wrote {out}/trials.csv, design.md, design.png")
    return 0 if outcome.chosen else 1
