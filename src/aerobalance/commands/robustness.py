"""``aerobalance robustness [PRESET…] [--wind still,light,moderate] [--seeds N] …``: the robustness
study (see :mod:`aerobalance.robustness`)."""

from __future__ import annotations

from pathlib import Path

from . import seconds


def add(sub):
    p = sub.add_parser("robustness", help="every configuration under each condition over many seeds: spread, ranking")
    p.add_argument("configs", nargs="*", metavar="PRESET", help="configurations (default: every chapter 2–4 preset)")
    p.add_argument(
        "--wind",
        default="still,light,moderate",
        help="comma-separated conditions: still, light, moderate, severe (default still,light,moderate)",
    )
    p.add_argument("--seeds", type=int, default=100, help="seeds per random condition (default 100)")
    p.add_argument("--uncertainty", action="store_true", help="draw masses, CoG offsets and link lengths per seed")
    p.add_argument("--position-hold", action="store_true", help="fly with the position-hold outer loop")
    p.add_argument("--realistic", action="store_true", help="the realistic rotor and sensor profile (s1000)")
    p.add_argument("--duration", type=seconds(), default=19.0, help="figure-eight period, s (default 19)")
    p.add_argument("--executor", default="local", help="local (processes, default) or ray")
    p.add_argument("--workers", type=int, default=None, help="processes or Ray CPUs (default: all cores)")
    p.add_argument("--out", default="out/robustness", help="output folder (default out/robustness); rerun to resume")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..model.core import field_error
    from ..plotting.robustness import ranking_figure, roll_boxes
    from ..presets import preset_names
    from ..robustness import WIND_CONDITIONS, Condition, ranking, run_study, statistics
    from ..tables import markdown, write_table

    winds = [w.strip() for w in args.wind.split(",") if w.strip()]
    for w in winds:
        if w not in WIND_CONDITIONS:
            raise field_error("--wind", f"a comma-separated list of {', '.join(WIND_CONDITIONS)}", args.wind)
    if isinstance(args.seeds, bool) or args.seeds < 1:
        raise field_error("--seeds", "an integer >= 1", args.seeds)
    configs = args.configs or [n for n in preset_names() if not n.startswith("pick/")]
    conditions = [Condition(w, args.position_hold, args.realistic) for w in winds]
    out = Path(args.out)
    groups = run_study(
        configs,
        conditions,
        args.seeds,
        out,
        uncertainty=args.uncertainty,
        duration=args.duration,
        executor=args.executor,
        workers=args.workers,
        progress=not args.no_progress,
    )
    stats, ranked = statistics(groups), ranking(groups)
    write_table(stats, out, "robustness", preamble="# Robustness: per configuration and condition\n\n")
    write_table(ranked, out, "ranking", preamble="# Ranking by median max |roll|, bootstrap intervals\n\n")
    roll_boxes(groups, out / "robustness_roll.png")
    ranking_figure(ranked, out / "ranking.png")
    print(markdown(ranked), end="")
    print(f"wrote {out}/robustness.md, ranking.md, robustness_roll.png, ranking.png")
    return 0
