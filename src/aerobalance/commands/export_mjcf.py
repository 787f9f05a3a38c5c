"""``aerobalance export-mjcf PRESET|FILE.toml [--out FILE.xml]``: the model as MuJoCo XML.

The MJCF is generated from the model (:func:`aerobalance.validation.mjcf.to_mjcf`), never
written by hand; open it with ``python -m mujoco.viewer --mjcf FILE.xml``.
"""

from __future__ import annotations

from pathlib import Path

from . import scenario_arg, seconds


def add(sub):
    p = sub.add_parser("export-mjcf", help="write a preset's or scenario's model as MuJoCo XML (MJCF)")
    p.add_argument("scenario", help="preset name or scenario .toml")
    p.add_argument("--out", default=None, help="output file (default out/<name>.xml)")
    p.add_argument("--timestep", type=seconds(0.1), default=5e-4, help="MuJoCo step, s (default 5e-4)")
    p.add_argument("--integrator", default="RK4", help="RK4 (default), Euler, implicit or implicitfast")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..outputs import safe_name, write_file_atomic
    from ..validation.mjcf import to_mjcf

    scenario = scenario_arg(args.scenario)
    xml = to_mjcf(scenario.model, args.timestep, args.integrator)
    out = Path(args.out) if args.out else Path("out", safe_name(scenario.name).replace("/", "_") + ".xml")
    write_file_atomic(out, xml)
    print(f"wrote {out} ({scenario.model.name}: {3 + scenario.model.n_joints} coordinates)")
    return 0
