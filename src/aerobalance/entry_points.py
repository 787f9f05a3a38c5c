"""Plug-ins from installed packages: an entry-point group read once, on first use."""

from __future__ import annotations

from collections.abc import Callable
from importlib.metadata import entry_points


class EntryPointGroup:
    """The entry points of ``group``, each loaded and passed to ``register`` the first time
    :meth:`load` is called in a process (later calls do nothing)."""

    def __init__(self, group: str, register: Callable[[type], object]):
        self.group = group
        self.register = register
        self.loaded = False

    def load(self) -> None:
        if self.loaded:
            return
        self.loaded = True
        for ep in entry_points(group=self.group):
            self.register(ep.load())
