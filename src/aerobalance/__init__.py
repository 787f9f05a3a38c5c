"""aerobalance: planar aerial manipulators and the mechanisms that balance them.

>>> import aerobalance as ab
>>> r = ab.simulate(ab.preset("sliding-battery", duration=19))
>>> r.summary["max_abs_roll_deg"]  # doctest: +SKIP
"""

from ._version import __version__
from .model import Model
from .presets import preset, preset_names
from .results import Result
from .scenario import Scenario, load, loads
from .simulate import simulate

__all__ = ["Model", "Result", "Scenario", "load", "loads", "preset", "preset_names", "simulate", "__version__"]
