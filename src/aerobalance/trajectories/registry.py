"""The trajectory registry: TOML ``type`` -> class, an explicit table plus plug-ins.

The built-in trajectories are listed in :data:`BUILTIN`. A trajectory defined elsewhere joins in
one of two ways, neither of which edits this package:

* :func:`register_trajectory` (a function call, typically next to the class), or
* an entry point in the ``aerobalance.trajectories`` group of an installed distribution
  (``[project.entry-points."aerobalance.trajectories"] spiral = "mypkg.spiral:Spiral"``), read
  the first time a ``type`` is not found among the registered ones or the table is listed.

See docs/extending.md ("Adding a trajectory") for the contract and a complete example.
"""

from __future__ import annotations

from ..entry_points import EntryPointGroup
from ..model.core import field_error
from ..model.io import dataclass_from_dict
from .base import Trajectory
from .figure_eight import FigureEight
from .hold import Hold
from .line import Line
from .picking import Picking

ENTRY_POINT_GROUP = "aerobalance.trajectories"
BUILTIN: tuple[type[Trajectory], ...] = (FigureEight, Hold, Line, Picking)

_REGISTRY: dict[str, type[Trajectory]] = {cls.type: cls for cls in BUILTIN}


def register_trajectory(cls: type[Trajectory]) -> type[Trajectory]:
    """Add a trajectory class under its ``type`` (usable as a class decorator); returns ``cls``.

    Raises a one-line error for a class that is not a :class:`Trajectory` dataclass with a
    non-empty ``type``, or whose ``type`` another class already holds.
    """
    if not (isinstance(cls, type) and issubclass(cls, Trajectory) and hasattr(cls, "__dataclass_fields__")):
        raise field_error("register_trajectory", "a dataclass subclassing aerobalance.trajectories.Trajectory", cls)
    name = cls.type
    if not isinstance(name, str) or not name:
        raise field_error(f"{cls.__name__}.type", "a non-empty string (the TOML type)", name)
    held = _REGISTRY.get(name)
    if held is not None and held is not cls:
        raise field_error(
            f"{cls.__name__}.type", f"a type not already registered (by {held.__module__}.{held.__qualname__})", name
        )
    _REGISTRY[name] = cls
    return cls


_ENTRY_POINTS = EntryPointGroup(ENTRY_POINT_GROUP, register_trajectory)


def trajectory_types() -> dict[str, type[Trajectory]]:
    """Every registered trajectory by TOML ``type`` (built-ins, registered ones, entry points)."""
    _ENTRY_POINTS.load()
    return dict(_REGISTRY)


def trajectory_class(name: str) -> type[Trajectory]:
    """The class registered under ``type = name`` (entry points are read on a miss)."""
    if name not in _REGISTRY:
        _ENTRY_POINTS.load()
    if name not in _REGISTRY:
        raise field_error("trajectory.type", f"one of {sorted(_REGISTRY)}", name)
    return _REGISTRY[name]


def trajectory_from_dict(d: dict) -> Trajectory:
    """A trajectory from its TOML table (``type`` and the class's fields)."""
    if not isinstance(d, dict):
        raise field_error("trajectory", "a table with a type", d)
    cls = trajectory_class(d.get("type"))
    return dataclass_from_dict(cls, d, "trajectory", f"a parameter of '{cls.type}'", skip=("type",))
