"""CLI subcommands, one module each; every module defines ``add(subparsers)``."""

from __future__ import annotations

from pathlib import Path


def scenario_arg(value: str, duration: float | None = None):
    """A preset name or a scenario TOML file (``--duration`` sets the preset's figure-eight)."""
    from ..presets import preset, preset_names
    from ..scenario import load
    if value in preset_names():
        if value.startswith("pick/") and duration:
            raise ValueError(f"--duration: a picking preset runs its own 20 s picking path, got {duration:g} s "
                             f"for {value}; set trajectory.total_time in a scenario file instead")
        return preset(value, duration=duration or 19.0)
    path = Path(value)
    if path.suffix == ".toml" or path.exists():
        if not path.exists():
            raise FileNotFoundError(f"scenario file {value} does not exist")
        scenario = load(path)
        return scenario.replace(duration=duration) if duration else scenario
    raise ValueError(f"scenario: must be a preset ({', '.join(preset_names())}) or a .toml file, got {value!r}")
