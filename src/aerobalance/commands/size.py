"""``aerobalance size [PRESET…] [--task figure-eight|pick|both] [--out DIR]``: actuator sizing (docs/sizing.md)."""

from __future__ import annotations

from pathlib import Path

from . import add_force

# (key, header, format) of the printed and Markdown table; the CSV has every field at full precision
COLUMNS = (
    ("configuration", "configuration", None),
    ("task", "task", None),
    ("joint", "joint", None),
    ("stroke", "stroke (m or rad)", "{:.3g}"),
    ("peak_effort", "peak force/torque (N or N·m)", "{:.3g}"),
    ("rms_effort", "RMS (N or N·m)", "{:.3g}"),
    ("peak_speed", "peak speed (m/s or rad/s)", "{:.3g}"),
    ("peak_power", "peak power (W)", "{:.3g}"),
    ("energy", "energy (J)", "{:.3g}"),
    ("position_margin", "position margin", "{:.3g}"),
    ("speed_margin", "speed margin", "{:.3g}"),
    ("catalogue", "requirement", None),
)


def add(sub):
    p = sub.add_parser("size", help="actuator sizing: per joint, the stroke, force or torque, speed, power and energy")
    p.add_argument(
        "configs",
        nargs="*",
        metavar="PRESET",
        help="configurations (default: every chapter 2–4 preset of `aerobalance list`)",
    )
    p.add_argument(
        "--task",
        default="both",
        help="figure-eight (19 s and 10 s), pick (the picking path, where the configuration has one) or both",
    )
    p.add_argument("--out", default="out/size", help="folder for sizing.csv and sizing.md (default out/size)")
    add_force(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from ..outputs import staged_folder
    from ..presets import preset_names
    from ..sizing import size
    from ..tables import markdown, write_table

    configs = args.configs or [n for n in preset_names() if not n.startswith("pick/")]
    out = Path(args.out)
    with staged_folder(out, force=args.force, marker="sizing.md") as partial:
        sized = size(configs, args.task)
        rows = [s.row() for s in sized]
        preamble = (
            "# Actuator sizing\n\nPer joint and task: the range used, the inverse dynamics' force or torque, "
            "speed, mechanical power |τ q̇| and the energy drawn ∫|τ q̇| dt; margins against the model's "
            "limits (negative: exceeded; — no limit in the model).\n\n"
        )
        write_table(rows, partial, "sizing", COLUMNS, preamble=preamble)
    print(markdown(rows, COLUMNS), end="")
    print(f"wrote {out}/")
    return 0 if all(s.completed for s in sized) else 1
