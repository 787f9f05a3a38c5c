"""CLI subcommands, one module each; every module defines ``add(subparsers)``."""

from __future__ import annotations

import argparse
from pathlib import Path


def scenario_arg(value: str, duration: float | None = None):
    """A preset name or a scenario TOML file (``--duration`` sets the preset's figure-eight)."""
    from ..presets import preset, preset_names
    from ..scenario import load

    if value in preset_names():
        if value.startswith("pick/") and duration:
            raise ValueError(
                f"--duration: a picking preset runs its own 20 s picking path, got {duration:g} s "
                f"for {value}; set trajectory.total_time in a scenario file instead"
            )
        return preset(value, duration=duration or 19.0)
    path = Path(value)
    if path.suffix == ".toml" or path.exists():
        scenario = load(path)
        return scenario.replace(duration=duration) if duration else scenario
    raise ValueError(f"scenario: must be a preset ({', '.join(preset_names())}) or a .toml file, got {value!r}")


def checked(spec, convert=float):
    """An argparse ``type`` that converts a flag's text and checks it against a schema
    :class:`~aerobalance.schema.Field` (so a flag and the scenario field it sets share one range)."""
    from ..model.core import ModelError

    def parse(text: str):
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {spec.allowed()}, got {text!r}") from None
        try:
            spec.check("", value)
        except ModelError as exc:
            raise argparse.ArgumentTypeError(str(exc).removeprefix(": ")) from None
        return value

    parse.__name__ = spec.kind  # argparse names the type in its messages
    return parse


def number(unit: str, low: float, high: float, open_low: bool = False):
    """The type of a numeric flag: a finite number in [low, high] (``open_low``: (low, high]) of ``unit``."""
    from ..schema import Field

    return checked(Field("number", unit, low, high, open_low=open_low))


def seconds(high: float = 1e6):
    """The type of a ``--duration``-like flag: a finite number of seconds in (0, high]."""
    return number("s", 0.0, high, open_low=True)


def add_force(p) -> None:
    p.add_argument(
        "--force",
        action="store_true",
        help="replace a non-empty --out that does not hold an earlier output of this command (an "
        "earlier output is always replaced as a whole; a run that fails or is interrupted leaves --out as it was)",
    )


# --- the options of the optional physical effects, shared by every command that runs scenarios -------
DEFAULT_GUST_DURATION = 2.0  # s, a --gust without its :D


def gust(text: str):
    """The type of ``--gust AX@T[:D]``: a 1 − cos gust peaking at AX m/s along x, from T s for D s
    (default 2 s), checked against the ``[[wind.gusts]]`` schema."""
    from ..model.core import ModelError
    from ..schema import check_scenario_dict
    from ..wind import Gust

    try:
        amplitude, when = text.split("@")
        start, _, duration = when.partition(":")
        table = {"start": float(start), "duration": float(duration or DEFAULT_GUST_DURATION)}
        table["amplitude"] = [float(amplitude), 0.0]
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be AX@T or AX@T:D (m/s@s:s), got {text!r}") from None
    try:
        check_scenario_dict({"wind": {"gusts": [table]}})
    except ModelError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return Gust(table["start"], table["duration"], tuple(table["amplitude"]))


def add_effects(p) -> None:
    """The options every running command shares to turn the optional physical effects on for a
    preset or a scenario file (docs/rotors-and-sensing.md, docs/wind.md); apply them with
    :func:`with_effects`. One ``--seed`` seeds every random effect alike."""
    from ..schema import SCENARIO

    p.add_argument("--rotors", action="store_true", help="the S1000's eight rotors (limits, lag) at their defaults")
    p.add_argument("--sensors", action="store_true", help="noisy, late sensors and a roll estimate at their defaults")
    p.add_argument(
        "--realistic",
        action="store_true",
        help='the profile realistic = "s1000": --rotors, --sensors and joint actuators',
    )
    p.add_argument(
        "--seed",
        type=checked(SCENARIO["sensors"]["seed"], int),
        default=None,
        help="seed of the sensors' noise and of the turbulence (default 0)",
    )
    p.add_argument(
        "--wind",
        choices=SCENARIO["wind"]["intensity"].choices,
        default=None,
        help="Dryden turbulence of this MIL-F-8785C intensity (with the S1000's aerodynamic defaults)",
    )
    p.add_argument(
        "--gust",
        type=gust,
        action="append",
        default=[],
        metavar="AX@T[:D]",
        help=f"a 1 − cos gust of AX m/s along x from T s, lasting D s (default {DEFAULT_GUST_DURATION:g}); "
        "repeatable; a negative AX as --gust=-1@5",
    )
    p.add_argument("--position-hold", action="store_true", help="hold the UAV's x with the default position loop")


def with_effects(scenario, args):
    """``scenario`` with the effects ``args`` (:func:`add_effects`) turn on; a table the scenario
    already has is kept (the wind's gusts are added to it), and ``--seed`` reseeds its noise."""
    import dataclasses

    from ..effects import EFFECT_TABLES, realistic

    if args.realistic:
        scenario = realistic(scenario)
    changes = {
        name: cls() for name, cls in EFFECT_TABLES.items() if getattr(args, name) and getattr(scenario, name) is None
    }
    scenario = scenario.replace(**changes) if changes else scenario
    if args.seed is not None and scenario.sensors is not None:
        scenario = scenario.replace(sensors=dataclasses.replace(scenario.sensors, seed=args.seed))
    return _with_wind(scenario, args)


def _with_wind(scenario, args):
    """``scenario`` with the wind and the position hold of ``--wind``, ``--gust``, ``--seed`` and
    ``--position-hold``."""
    from dataclasses import replace

    from ..wind import PositionHold, Wind

    wind = scenario.wind
    if args.wind or args.gust or (args.seed is not None and wind is not None):
        wind = wind or Wind()
        if args.wind:
            wind = replace(wind, model="dryden", intensity=args.wind, w20=None)
        if args.seed is not None:
            wind = replace(wind, seed=args.seed)
        wind = replace(wind, gusts=wind.gusts + tuple(args.gust))
    controller = scenario.controller
    if args.position_hold and controller.position is None:
        controller = replace(controller, position=PositionHold())
    if wind == scenario.wind and controller == scenario.controller:
        return scenario
    return scenario.replace(wind=wind, controller=controller)
