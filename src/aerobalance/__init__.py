"""aerobalance: planar aerial manipulators and the mechanisms that balance them.

>>> import aerobalance as ab
>>> r = ab.simulate(ab.preset("sliding-battery", duration=19))
>>> r.summary["max_abs_roll_deg"]  # doctest: +SKIP
"""

__version__ = "0.1.0"

from .presets import preset, preset_names  # noqa: E402
from .scenario import Scenario, load, loads  # noqa: E402
from .simulate import simulate  # noqa: E402

__all__ = ["Scenario", "load", "loads", "preset", "preset_names", "simulate", "__version__"]
