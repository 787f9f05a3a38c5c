"""``aerobalance import-urdf ARM.urdf --plane xz --mount x,y,angle --out model.toml``: a planar
model of a robot description, on the UAV (:mod:`aerobalance.model.urdf`).

The file written is a scenario file holding the ``[model]`` table (and ``ee_point``), so
``aerobalance run model.toml`` runs it with the default laws and controller; copy its table into
any scenario file to run it with others.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def mount(text: str) -> tuple[float, float, float]:
    """``x,y,angle``: the arm's root on the UAV, m, m, rad (body frame)."""
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3 or not all(abs(v) < 1e3 for v in values):
        raise argparse.ArgumentTypeError(f"must be x,y,angle (m, m, rad), got {text!r}")
    return values  # type: ignore[return-value]


def add(sub):
    p = sub.add_parser("import-urdf", help="a planar model of a URDF arm mounted on the UAV, as a scenario file")
    p.add_argument("urdf", help="the robot description (.urdf)")
    p.add_argument(
        "--plane", default="xz", help="the URDF's plane the arm moves in: model x, y = its two axes (default xz)"
    )
    p.add_argument(
        "--mount", type=mount, default=(0.0, 0.0, 0.0), help="x,y,angle of the root link on the UAV (m, m, rad)"
    )
    p.add_argument("--uav", default="uav", help="the catalogue part of the UAV (default uav: the DJI S1000)")
    p.add_argument(
        "--add",
        action="append",
        default=[],
        metavar="PART",
        help="a catalogue part added after the arm (e.g. battery-fixed)",
    )
    p.add_argument("--ee", default=None, help="the point the trajectory moves (default: ee, else the only point)")
    p.add_argument("--out", default=None, help="output file (default out/<robot>.toml)")
    p.set_defaults(func=run)


def run(args) -> int:
    import xml.etree.ElementTree as ET

    import tomli_w

    from ..model.urdf import planar_model
    from ..outputs import safe_name, write_file_atomic

    path = Path(args.urdf)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such file")
    robot = ET.parse(path).getroot().get("name") or path.stem
    table = planar_model(path, args.plane, args.mount, uav=args.uav, add=tuple(args.add), name=robot)
    points = list(table.get("points", {}))
    ee = args.ee or ("ee" if "ee" in points else points[0] if len(points) == 1 else None)
    if ee not in points:
        raise ValueError(f"--ee: one of the model's points {points} (a fixed tool link's name), got {ee!r}")
    out = Path(args.out) if args.out else Path("out", safe_name(robot) + ".toml")
    header = (
        f"# {path.name} imported by aerobalance import-urdf in the {args.plane} plane, mounted at "
        f"{','.join(f'{v:g}' for v in args.mount)} on {args.uav}\n"
    )
    write_file_atomic(out, header + tomli_w.dumps({"ee_point": ee, "model": table}))
    joints = [b["joint"]["name"] for b in table["bodies"].values() if b["joint"]["type"] != "fixed"]
    print(f"wrote {out} ({robot}: joints {', '.join(joints)}; end-effector {ee})")
    return 0
