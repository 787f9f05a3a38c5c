"""``aerobalance run`` and ``aerobalance list``."""

from __future__ import annotations

from pathlib import Path

from . import add_effects, add_force, scenario_arg, seconds, with_effects


def add(sub):
    p = sub.add_parser("run", help="simulate a preset or a scenario file")
    p.add_argument("scenario", help="preset name or scenario .toml")
    p.add_argument(
        "--out",
        default=None,
        help="output folder (default out/<name>); written in full or not at all: the run goes "
        "to a temporary folder beside it, renamed into place when complete",
    )
    p.add_argument("--duration", type=seconds(), default=None, help="figure-eight period / run length, s")
    p.add_argument("--format", default="csv", help="comma-separated: csv (default), npz, parquet, mat")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.add_argument(
        "--allow-violations",
        action="store_true",
        help="exit 0 when the run completes having left a joint's position, velocity or a wheel's speed "
        "limit (default: exit 1 unless the scenario's stops.accept_violations lists each)",
    )
    add_force(p)
    add_effects(p)
    p.set_defaults(func=run)
    q = sub.add_parser("list", help="list the presets")
    q.set_defaults(func=list_presets)


def run(args) -> int:
    from ..outputs import default_folder, staged_folder
    from ..simulate import simulate
    from ..timeseries import check_formats

    formats = check_formats(tuple(f.strip() for f in args.format.split(",") if f.strip()) or ("",))
    scenario = with_effects(scenario_arg(args.scenario, args.duration), args)
    out = Path(args.out) if args.out else default_folder(scenario.name)
    with staged_folder(out, force=args.force) as partial:
        result = simulate(scenario)
        result.save(partial, formats)
        if not args.no_plots:
            result.plot(partial)
    print(result.line())
    print(f"wrote {out}/")
    if result.termination != "completed":
        return 1
    return 0 if args.allow_violations or not result.unaccepted_violations else 1


def list_presets(args) -> int:
    from ..presets import preset_info, preset_names

    for name in preset_names():
        section, description = preset_info(name)
        print(f"{name:30s} §{section:4s} {description}")
    return 0
