"""``aerobalance sweep SPEC.toml --out DIR``: a design sweep, resumable (see :mod:`aerobalance.sweep`)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path


def add(sub):
    p = sub.add_parser("sweep", help="run a design sweep (grid, zip, ranges, random samples); resumable")
    p.add_argument("spec", help="sweep specification .toml, or a shipped one by name (rs_study)")
    p.add_argument("--out", default=None, help="output folder (default out/sweeps/<name>); rerun to resume")
    p.add_argument("--executor", choices=("local", "ray"), default="local", help="local process pool (default) or Ray")
    p.add_argument("--workers", type=int, default=None, help="processes / Ray CPUs (default: all cores)")
    p.add_argument("--address", default=None, help="Ray cluster address (default: a local Ray instance)")
    p.add_argument("--chunk", type=int, default=None, help="runs per batch call (default: up to 16)")
    p.add_argument("--no-plots", action="store_true", help="skip the metric-vs-parameter figures")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..model.core import field_error
    from ..sweep import load_spec, run_sweep

    spec = load_spec(args.spec)
    if args.address and args.executor != "ray":
        raise field_error("--address", "used with --executor ray", args.address)
    if args.workers is not None and args.workers > 256:
        raise field_error("--workers", "<= 256 (processes)", args.workers)
    if args.chunk is not None and args.chunk < 1:
        raise field_error("--chunk", ">= 1", args.chunk)
    from ..outputs import check_folder_target, default_folder

    out = Path(args.out) if args.out else default_folder(spec.name, "sweeps")
    check_folder_target(out)
    done = run_sweep(
        spec,
        out,
        executor=args.executor,
        workers=args.workers,
        address=args.address,
        chunk_size=args.chunk,
        progress=not args.no_progress,
        plots=not args.no_plots,
    )
    causes = Counter(done.table["termination"])
    ends = ", ".join(f"{n} {cause}" for cause, n in sorted(causes.items(), key=lambda kv: -kv[1]))
    print(
        f"{spec.name}: {done.total} runs ({ends}); {done.computed} computed now, "
        f"{done.total - done.computed} read from the record"
    )
    print(f"wrote {out}/ ({', '.join(p.name for p in done.files[:2])}, record runs.jsonl)")
    return 0
