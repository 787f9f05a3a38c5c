"""``aerobalance validate PRESET|FILE.toml [--duration S] [--out DIR] [--all] [--dt-study] [--wind …]``.

Runs the scenario, replays it in MuJoCo (:mod:`aerobalance.validation.replay`) and prints and
writes the metrics (``validate.json``, ``validate.md``/``.csv``) and the overlay figures;
``--dt-study`` repeats it at our Δt = 1, 0.5, 0.25 ms (``dt_study.*``). Exit 0 when every
replay passes its tolerance, 1 otherwise.
"""

from __future__ import annotations

import json
from pathlib import Path

from . import add_effects, scenario_arg, seconds, with_effects

DURATION = 10.0  # s: the figure-eight of presets validated by default (issue 8)

# (key, header, format) of a validation row; the shares are of our peak values
COLUMNS = (
    ("preset", "preset", "{}"),
    ("run", "run", "{}"),
    ("compared_s", "compared (s)", "{:.3f}"),
    ("max_abs_droll", "max abs Δroll (rad)", "{:.2e}"),
    ("droll_pct", "Δroll/peak (%)", "{:.3g}"),
    ("max_abs_dx", "max abs Δx (m)", "{:.2e}"),
    ("dx_pct", "Δx/peak (%)", "{:.3g}"),
    ("max_abs_dy", "max abs Δy (m)", "{:.2e}"),
    ("dy_pct", "Δy/peak (%)", "{:.3g}"),
    ("joint_tracking_error", "joint tracking (rad, m)", "{:.1e}"),
    ("passed", "pass", "{}"),
)
DT_COLUMNS = (("preset", "preset", "{}"), ("dt_ms", "our Δt (ms)", "{:g}")) + COLUMNS[1:]


def add(sub):
    p = sub.add_parser("validate", help="replay a run in MuJoCo and compare UAV x, y and roll")
    p.add_argument("scenario", nargs="?", help="preset name or scenario .toml (not with --all)")
    p.add_argument("--all", action="store_true", help="every registered preset, as a table")
    p.add_argument(
        "--duration",
        type=seconds(),
        default=None,
        help="figure-eight period / run length, s (default: 10 for presets, the file's own)",
    )
    p.add_argument("--out", default=None, help="output folder (default out/validate[/<name>])")
    p.add_argument("--dt-study", action="store_true", help="repeat at our Δt = 1, 0.5, 0.25 ms")
    p.add_argument("--timestep", type=seconds(0.1), default=2.5e-4, help="largest MuJoCo RK4 step, s (default 2.5e-4)")
    p.add_argument(
        "--full",
        action="store_true",
        help="compare all that ran, also past a condition of 1e4 or a joint acceleration of 1e3",
    )
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    add_effects(p)
    p.set_defaults(func=run)


def _scenarios(args):
    from ..presets import preset_names

    if args.all == bool(args.scenario):
        raise ValueError("scenario: give one PRESET|FILE.toml, or --all")
    names = preset_names() if args.all else [args.scenario]

    def duration(name):
        # figure-eight presets run the 10 s unless told otherwise; a file keeps its own length,
        # and so do the picking presets under --all (one of them alone refuses a --duration)
        if name not in preset_names():
            return args.duration
        if name.startswith("pick/"):
            return None if args.all else args.duration
        return args.duration or DURATION

    return [with_effects(scenario_arg(n, duration(n)), args) for n in names]


def _tolerances(scenario):
    """The preset's own tolerances (docs/validation.md) when ``scenario`` is a preset's validation run
    (its 10 s figure-eight or picking path, any Δt); None otherwise (the general rule)."""
    from ..presets import preset, preset_names, validation_tolerances

    if scenario.name not in preset_names():
        return None
    if scenario.replace(dt=1e-3) != preset(scenario.name, duration=DURATION):
        return None
    return validation_tolerances(scenario.name, scenario.dt)


def _file_name(name: str) -> str:
    from ..outputs import safe_name

    return safe_name(name).replace("/", "_")  # '..' or an absolute name stays under out/validate


def _print_and_write(rows, out: Path, stem: str, columns, preamble: str) -> None:
    from ..tables import markdown, write_table

    write_table(rows, out, stem, columns, preamble)
    clean = [{k: v for k, v in r.items() if not isinstance(v, (list, tuple))} for r in rows]
    (out / f"{stem}.json").write_text(json.dumps(clean, indent=2, default=float) + "\n")
    print(markdown(rows, columns), end="")


def run(args) -> int:
    from ..validation.replay import DT_STUDY, table_row, validate

    scenarios = _scenarios(args)
    out = Path(args.out or (Path("out") / "validate" / ("" if args.all else _file_name(scenarios[0].name))))
    out.mkdir(parents=True, exist_ok=True)
    plots = not args.no_plots
    if plots:
        from ..plotting import save
        from ..plotting.validation import dt_study_figure, overlay_figure
    note = (
        f"MuJoCo RK4, largest step {args.timestep:g} s; allowed: a preset's own tolerances for its 10 s "
        "figure-eight or picking path (docs/validation.md), else max(2 % of our peak, 1e-4 rad or m · Δt/1 ms); "
        "joint tracking ≤ 1e-6. "
        + (
            "All that ran is compared.\n\n"
            if args.full
            else "Runs are compared up to the first sample whose task-matrix condition exceeds 1e4 or whose "
            "joint accelerations exceed 1e3 rad/s² (m/s²).\n\n"
        )
    )
    rows, study = [], []
    ok = True
    for scenario in scenarios:
        result, rep = validate(scenario, args.timestep, full=args.full, tolerances=_tolerances(scenario))
        rows.append(table_row(scenario.name, rep))
        ok = ok and rep.metrics["passed"]
        if plots:
            save(overlay_figure(rep, result.q0, scenario.name), out / f"validation_{_file_name(scenario.name)}.png")
        if args.dt_study:
            for dt in DT_STUDY:
                changed = scenario.replace(dt=dt)
                _, rep_dt = validate(changed, args.timestep, full=args.full, tolerances=_tolerances(changed))
                study.append(dict(table_row(scenario.name, rep_dt), dt_ms=1e3 * dt))
    _print_and_write(rows, out, "validate", COLUMNS, note)
    if args.dt_study:
        print()
        _print_and_write(study, out, "dt_study", DT_COLUMNS, "Δt study. " + note)
        if plots:
            save(dt_study_figure(study), out / "validation_dt_study.png")
    print(f"wrote {out}/")
    return 0 if ok else 1
