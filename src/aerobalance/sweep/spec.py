"""The sweep specification: its TOML form, validated into a :class:`SweepSpec` (see :mod:`aerobalance.sweep`).

Sweep files shipped with the package (:data:`SPECS`, such as the study's ``rs_study``) load by name.
"""

from __future__ import annotations

import difflib
import hashlib
import itertools
import json
import math
import tomllib
from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path

import numpy as np

from .. import schema
from ..model import check_keys, field_error
from .paths import applied, flatten, kind, parse_path, same_kind, walk

DEFAULT_METRICS = ("max_abs_roll_deg", "max_abs_dx", "max_abs_dy", "ee_max_error", "termination")
MODES = ("grid", "zip")
SPECS = files(__package__) / "specs"
_SPEC_KEYS = {"name", "description", "base", "duration", "mode", "metrics", "parameters"}
_SOURCES = ("values", "range", "random")


@dataclass(frozen=True)
class Parameter:
    """One swept field: its dict-form path and the values it takes (expanded)."""

    path: str
    values: tuple


@dataclass(frozen=True)
class Run:
    """One point of the sweep: its position in the expansion, id and {path: value}."""

    index: int
    run_id: str
    values: dict


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep (see the module docstring for the TOML form).

    Attributes
    ----------
    base : Scenario
        The resolved base scenario; ``base_dict`` is its ``to_dict()``.
    parameters : tuple of Parameter
    mode : {'grid', 'zip'}
    metrics : tuple of str
        Summary keys collected per run (``termination`` is always a column).
    """

    name: str
    base: object
    base_dict: dict
    parameters: tuple[Parameter, ...]
    mode: str = "grid"
    metrics: tuple[str, ...] = DEFAULT_METRICS
    description: str = ""

    @property
    def base_hash(self) -> str:
        return self.base.hash()

    @property
    def paths(self) -> tuple[str, ...]:
        return tuple(p.path for p in self.parameters)

    def runs(self) -> list[Run]:
        """Every run in expansion order (grid: the first parameter varies slowest)."""
        columns = [p.values for p in self.parameters]
        combos = itertools.product(*columns) if self.mode == "grid" else zip(*columns)
        base = self.base_hash
        return [Run(i, run_id(base, self.paths, combo), dict(zip(self.paths, combo))) for i, combo in enumerate(combos)]

    def scenario(self, values: dict):
        """The base scenario with ``{path: value}`` applied, validated by ``scenario_from_dict``."""
        return build_scenario(self.base_dict, values)


def run_id(base_hash: str, paths, values) -> str:
    """16 hex digits of SHA-256 over the base scenario's hash and the run's (path, value) pairs."""
    text = json.dumps({"base": base_hash, "values": [[p, v] for p, v in zip(paths, values)]})
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def build_scenario(base_dict: dict, values: dict):
    """Apply ``{path: value}`` to a copy of a scenario dict and rebuild the scenario from it."""
    from ..scenario import scenario_from_dict

    return scenario_from_dict(applied(base_dict, values))


def _number(field: str, value, integer=False):
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or (not integer and not math.isfinite(value)):
        raise field_error(field, "an integer" if integer else "a finite number", value)
    return value


def _expand(field: str, d: dict, current) -> tuple:
    """The values of one ``[[parameters]]`` table, checked against the field's current value."""
    given = [k for k in _SOURCES if k in d]
    if len(given) != 1:
        raise field_error(field, f"exactly one of {', '.join(_SOURCES)}", given or None)
    source = given[0]
    if source == "values":
        values = d["values"]
        if not isinstance(values, list) or not values:
            raise field_error(f"{field}.values", "a non-empty list", values)
        for i, v in enumerate(values):
            if not same_kind(current, v):
                raise field_error(f"{field}.values[{i}]", f"{kind(current)} like the base value {current!r}", v)
        return tuple(float(v) if kind(v) == "a number" else v for v in values)
    if kind(current) != "a number":
        raise field_error(f"{field}.{source}", f"values = [...] for a field that is {kind(current)}", d[source])
    table = d[source]
    keys = ("start", "stop", "num") if source == "range" else ("low", "high", "n", "seed")
    check_keys(f"{field}.{source}", table, set(keys))
    for k in keys[:-1] if source == "random" else keys:
        if k not in table:
            raise field_error(f"{field}.{source}.{k}", "given", None)
    count = keys[2]
    n = _number(f"{field}.{source}.{count}", table[count], integer=True)
    if n <= 0:
        raise field_error(f"{field}.{source}.{count}", "an integer >= 1 (the range is empty)", n)
    a = _number(f"{field}.{source}.{keys[0]}", table[keys[0]])
    b = _number(f"{field}.{source}.{keys[1]}", table[keys[1]])
    if source == "range":
        return tuple(float(v) for v in np.linspace(a, b, n))
    if not a < b:
        raise field_error(f"{field}.random", "low < high", [a, b])
    seed = _number(f"{field}.random.seed", table.get("seed", 0), integer=True)
    return tuple(float(v) for v in np.random.default_rng(seed).uniform(a, b, n))


def _base_scenario(base, duration, root: Path):
    from ..presets import preset, preset_names
    from ..scenario import load

    if duration is not None and (isinstance(duration, bool) or not isinstance(duration, (int, float)) or duration <= 0):
        raise field_error("duration", "> 0 s", duration)
    if not isinstance(base, str) or not base:
        raise field_error("base", f"a preset ({', '.join(preset_names())}) or a scenario .toml path", base)
    if base in preset_names():
        return preset(base, duration=float(duration or 19.0))
    path = Path(base) if Path(base).is_absolute() else root / base
    if not path.exists():
        raise field_error("base", f"a preset ({', '.join(preset_names())}) or an existing scenario file", base)
    if path.suffix != ".toml" or not path.is_file():
        raise field_error("base", f"a preset ({', '.join(preset_names())}) or a scenario .toml file", base)
    scenario = load(path)
    return scenario.replace(duration=float(duration)) if duration else scenario


def summary_keys(scenario) -> list[str]:
    """The scalar summary keys a run of ``scenario`` reports (from a 10-step probe run)."""
    from ..simulate import simulate

    return list(flatten(simulate(scenario.replace(duration=10 * scenario.dt)).summary))


def spec_from_dict(d: dict, root: Path = Path("."), name: str = "sweep") -> SweepSpec:
    """Validate a sweep table; ``root`` is the folder a relative ``base`` path is read from."""
    check_keys("sweep", d, _SPEC_KEYS)
    schema.check_sweep_dict(d)
    if "base" not in d:
        raise field_error("base", "a preset name or a scenario .toml path", None)
    base = _base_scenario(d["base"], d.get("duration"), Path(root))
    base_dict = base.to_dict()
    mode = d.get("mode", "grid")
    if mode not in MODES:
        raise field_error("mode", f"one of {', '.join(MODES)}", mode)
    tables = d.get("parameters")
    if not isinstance(tables, list) or not tables:
        raise field_error("parameters", "at least one [[parameters]] table", tables)
    params = []
    for i, t in enumerate(tables):
        field = f"parameters[{i}]"
        check_keys(field, t, {"path", *_SOURCES})
        if "path" not in t:
            raise field_error(f"{field}.path", "a dotted path such as 'controller.roll.kp'", None)
        path = t["path"]
        node, key = walk(base_dict, parse_path(path, f"{field}.path"), path, f"{field}.path")
        if kind(node[key]) == "a table":
            raise field_error(f"{field}.path", "a number, string, boolean or list field (not a table)", path)
        if path in [p.path for p in params]:
            raise field_error(f"{field}.path", "a field not swept by another [[parameters]] table", path)
        params.append(Parameter(path, _expand(field, t, node[key])))
    schema.check_run_count(mode, [len(p.values) for p in params])
    if mode == "zip" and len({len(p.values) for p in params}) > 1:
        raise field_error(
            "mode", "'grid' or parameters of equal length for 'zip'", {p.path: len(p.values) for p in params}
        )
    metrics = d.get("metrics", list(DEFAULT_METRICS))
    if not isinstance(metrics, list) or not metrics or not all(isinstance(m, str) for m in metrics):
        raise field_error("metrics", "a non-empty list of summary keys", metrics)
    known = summary_keys(base)
    for i, m in enumerate(metrics):
        if m not in known:
            near = difflib.get_close_matches(m, known, n=3, cutoff=0.5)
            raise field_error(
                f"metrics[{i}]",
                f"a scalar summary key (nearest: {', '.join(near) or 'none'}; valid: {', '.join(known)})",
                m,
            )
    if "termination" not in metrics:
        metrics = metrics + ["termination"]
    return SweepSpec(
        name=d.get("name", name),
        base=base,
        base_dict=base_dict,
        parameters=tuple(params),
        mode=mode,
        metrics=tuple(dict.fromkeys(metrics)),
        description=d.get("description", ""),
    )


def shipped_specs() -> list[str]:
    """The names of the sweep specs shipped with the package (``rs_study``)."""
    return sorted(p.name.removesuffix(".toml") for p in SPECS.iterdir() if p.name.endswith(".toml"))


def shipped_spec(name: str) -> dict:
    """The TOML table of a shipped sweep spec (to run as is, or with fields changed)."""
    if name not in shipped_specs():
        raise field_error("sweep", f"one of the shipped specs ({', '.join(shipped_specs())})", name)
    return tomllib.loads((SPECS / f"{name}.toml").read_text())


def load_spec(path) -> SweepSpec:
    """Read and validate a sweep TOML file, or a shipped spec by name (``"rs_study"``)."""
    if str(path) in shipped_specs() and not Path(path).exists():
        return spec_from_dict(shipped_spec(str(path)), Path(str(SPECS)), str(path))
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"sweep file {path} does not exist (shipped specs: {', '.join(shipped_specs())})")
    return spec_from_dict(schema.read_toml(path, "sweep file"), path.parent, path.stem)
