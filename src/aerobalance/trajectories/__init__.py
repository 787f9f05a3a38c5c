"""End-effector trajectories: position, velocity and acceleration offsets from the start point.

The contract is :class:`~aerobalance.trajectories.base.Trajectory`; the built-ins are the
figure-eight, hold, line and picking paths; :mod:`~aerobalance.trajectories.registry` maps TOML
``type`` names to classes and takes plug-ins (:func:`register_trajectory`, entry points);
:func:`~aerobalance.trajectories.checks.check_trajectory` is the conformance suite.
"""

from .base import Trajectory, quintic
from .checks import check_trajectory
from .figure_eight import FigureEight
from .hold import Hold
from .line import Line
from .picking import Picking
from .registry import ENTRY_POINT_GROUP, register_trajectory, trajectory_class, trajectory_from_dict, trajectory_types

__all__ = [
    "ENTRY_POINT_GROUP",
    "FigureEight",
    "Hold",
    "Line",
    "Picking",
    "Trajectory",
    "check_trajectory",
    "quintic",
    "register_trajectory",
    "trajectory_class",
    "trajectory_from_dict",
    "trajectory_types",
]
