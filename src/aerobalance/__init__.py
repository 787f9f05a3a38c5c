"""aerobalance: planar aerial manipulators and the mechanisms that balance them.

>>> import aerobalance as ab
>>> r = ab.simulate(ab.preset("sliding-battery", duration=19))
>>> r.summary["max_abs_roll_deg"]  # doctest: +SKIP
"""

import sys
import types
from collections.abc import Callable
from importlib import import_module
from typing import TYPE_CHECKING

from ._version import __version__

if TYPE_CHECKING:
    from .results import Result
    from .scenario import Scenario

# the public names load on first use: ``import aerobalance`` and the CLI's ``list`` and ``--help``
# do not pay for numba, scipy or the compiled loop
_PUBLIC = {
    "Model": "model",
    "Result": "results",
    "Scenario": "scenario",
    "load": "scenario",
    "loads": "scenario",
    "preset": "presets",
    "preset_names": "presets",
}

__all__ = ["Model", "Result", "Scenario", "load", "loads", "preset", "preset_names", "simulate", "__version__"]


class _Package(types.ModuleType):
    """This package's module type: the public names load on first access.

    ``simulate`` is a property because it shares its name with the submodule
    ``aerobalance.simulate``, which the import system binds on the package once imported; the
    property keeps ``aerobalance.simulate`` the function either way.
    """

    def __getattr__(self, name: str) -> object:
        if name not in _PUBLIC:
            raise AttributeError(f"module 'aerobalance' has no attribute {name!r}")
        value = getattr(import_module(f".{_PUBLIC[name]}", __name__), name)
        setattr(self, name, value)
        return value

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | set(__all__))

    @property
    def simulate(self) -> "Callable[[Scenario], Result]":
        return import_module(".simulate", __name__).simulate

    @simulate.setter
    def simulate(self, submodule: object) -> None:
        pass  # the import system binding the submodule: the function stays


sys.modules[__name__].__class__ = _Package
