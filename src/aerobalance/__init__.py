"""aerobalance: planar aerial manipulators and the mechanisms that balance them.

>>> import aerobalance as ab
>>> r = ab.simulate(ab.preset("sliding-battery", duration=19))
>>> r.summary["max_abs_roll_deg"]  # doctest: +SKIP
"""

from ._version import __version__

# the public names load on first use (PEP 562): ``import aerobalance`` and the CLI's ``list`` and
# ``--help`` do not pay for numba, scipy or the compiled loop
_PUBLIC = {"Model": "model", "Result": "results", "Scenario": "scenario", "load": "scenario", "loads": "scenario",
           "preset": "presets", "preset_names": "presets", "simulate": "simulate"}

__all__ = ["Model", "Result", "Scenario", "load", "loads", "preset", "preset_names", "simulate", "__version__"]


def __getattr__(name):
    if name not in _PUBLIC:
        raise AttributeError(f"module 'aerobalance' has no attribute {name!r}")
    from importlib import import_module
    value = getattr(import_module(f".{_PUBLIC[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_PUBLIC))
