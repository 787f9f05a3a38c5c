"""Preset models: the DJI S1000 UAV and the arms and mechanisms of the study, as data.

Each model is a file of :file:`catalogue/` naming the parts it is made of (``parts =
["uav", "arm-2r", "battery-slider"]``, bodies in that order, which is the joint order) and
optional overrides of their fields (``[bodies.link1] parent = "battery"``); the parts are
model tables in :file:`catalogue/parts/`. Only the UAV's mass and inertia, the battery mass and
its offset r_s, the slider range and the joint limits come from the study; every other number is
an **assumption** (docs/assumptions.md, :data:`aerobalance.assumptions.ASSUMPTIONS`), written
next to it in its part file and overridable in a scenario file.
"""

from __future__ import annotations

import copy
import tomllib
from functools import cache
from importlib.resources import files

from .core import Model, field_error
from .io import model_from_dict

CATALOGUE = files(__package__) / "catalogue"
ARMS = ("2r", "3r")
MECHANISMS = ("fixed-battery", "slider", "pendulum", "dual-arm", "wheel", "arm-on-slider")


def merged(base: dict, changes: dict) -> dict:
    """``base`` with ``changes`` laid over it: tables merge key by key, anything else is replaced."""
    out = dict(base)
    for key, value in changes.items():
        out[key] = merged(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def model_names() -> list[str]:
    """The names of the catalogue's models (``2r-slider``, …), sorted."""
    return sorted(p.name.removesuffix(".toml") for p in CATALOGUE.iterdir() if p.name.endswith(".toml"))


@cache
def _read(path) -> dict:
    return tomllib.loads(path.read_text())


def part_names() -> list[str]:
    """The names of the catalogue's parts (``uav``, ``arm-2r``, ``battery-fixed``, …), sorted."""
    return sorted(p.name.removesuffix(".toml") for p in (CATALOGUE / "parts").iterdir() if p.name.endswith(".toml"))


def part_table(name: str) -> dict:
    """A catalogue part's model table (a copy: the caller may edit it)."""
    if name not in part_names():
        raise field_error("part", f"a catalogue part ({', '.join(part_names())})", name)
    return copy.deepcopy(_read(CATALOGUE / "parts" / f"{name}.toml"))


def model_table(name: str) -> dict:
    """The ``[model]`` table of a catalogue model: its parts merged in order, then its overrides
    (a copy: the caller may edit it)."""
    if name not in model_names():
        raise field_error("model", f"a preset model ({', '.join(model_names())}) or a [model] table", name)
    spec = dict(_read(CATALOGUE / f"{name}.toml"))
    table = {"name": name}
    for part in spec.pop("parts"):
        table = merged(table, part_table(part))
    return copy.deepcopy(merged(table, spec))


def load_model(name: str) -> Model:
    """A catalogue model by name, validated (:func:`aerobalance.model.model_from_dict`)."""
    return model_from_dict(model_table(name))


def uam(arm: str = "2r", mechanism: str = "fixed-battery") -> Model:
    """A UAV + arm + balancing mechanism model: the catalogue model ``<arm>-<mechanism>``.

    Parameters
    ----------
    arm : {'2r', '3r'}
    mechanism : {'fixed-battery', 'slider', 'pendulum', 'dual-arm', 'wheel', 'arm-on-slider'}
        'dual-arm' exists for the 2r arm only (the study's §2.4).
    """
    if arm not in ARMS:
        raise ValueError(f"arm: must be '2r' or '3r', got {arm!r}")
    if mechanism not in MECHANISMS:
        raise ValueError(f"mechanism: must be one of {', '.join(MECHANISMS)}, got {mechanism!r}")
    if f"{arm}-{mechanism}" not in model_names():
        raise ValueError(f"mechanism: {mechanism!r} is defined for the 2r arm only (the study's §2.4), got arm {arm!r}")
    return load_model(f"{arm}-{mechanism}")
