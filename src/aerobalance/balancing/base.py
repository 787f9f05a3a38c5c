"""The plug-in family of balancing laws: the contract every law keeps (study §2–§4).

A configuration is a model + balancing laws + a solver. Each law adds rows to the task stack
A q̇_m = b that the compiled loop solves every step (docs/equations.md, "Task stack"), and may
update its own memory after the solve and after the inverse dynamics. It never runs Python per
step: its behaviour is compiled hooks, its parameters a named record.

Contract of a law (every registered law passes ``tests/test_conformance.py``):

1. ``kind`` is its registry name and TOML ``type``; its parameters are dataclass fields of
   plain types, and ``from_dict(law.to_dict()) == law`` (TOML round trip).
2. ``n_rows`` is the number of task rows it adds: the one place the row count is decided.
3. ``validate(model, sets)`` raises :class:`~aerobalance.model.ModelError` naming the field,
   the allowed range and the value when it cannot act on the model.
4. ``Params`` is a :class:`typing.NamedTuple` of ``int`` and ``float`` fields, and
   ``compile(model, sets)`` returns one; the compiled hooks read it through ``slots(Params)``
   (``d.law_i[t, P.joint]``, ``d.law_f[t, P.mass]``) and read nothing else of the law.
5. ``rows(k, cm, d, t, r)`` (compiled) writes rows ``r … r + n_rows − 1`` of ``d.A``, ``d.b``
   from the state at step k (:class:`~aerobalance.run_data.Data`; ``t`` is the law's index).
   ``after_solve(k, cm, d, t)`` and ``after_dynamics(k, cm, d, t)`` (compiled, optional)
   update ``d.law_state[t]`` once the joint rates, then the reactions, of step k are known.
   A law that reads a reaction sets ``needs_reaction = True``; the loop then runs the
   inverse dynamics every step.
6. ``start_residuals(model, q, sets)`` returns the equations (a list of floats, zero when
   met) that the balanced start must satisfy, solved together with the arm (docs/design.md).
7. ``cancelled_static_moment(model, q, sets)`` is the static moment about the UAV CoG
   (N·m) the law cancels at rest without moving the system CoG (the wheel's, say); the roll
   integrator is preloaded with what is left.
8. A law never mutates the model or its own fields; equal inputs give equal outputs.
9. ``example()`` gives a scenario that uses it (a plug-in's own; the study's laws are in presets).
"""

from __future__ import annotations

import dataclasses
from collections import namedtuple
from typing import TYPE_CHECKING, Any, ClassVar, NamedTuple, cast, get_type_hints

import numpy as np

from ..layout import LAW_FLOAT_SLOTS, LAW_INT_SLOTS, LAW_ROWS
from ..model.core import Body, Model, field_error
from ..model.io import dataclass_from_dict, dataclass_to_dict

if TYPE_CHECKING:  # the scenario imports the laws
    from ..scenario import Scenario, SetTable


def slots(params: type[NamedTuple]) -> Any:
    """Where the compiled hooks find each field of a law's ``Params``: a named tuple of indices,
    ints into ``law_i`` (after the code and row count), floats into ``law_f``, in field order."""
    ints = floats = 0
    index = []
    hints = get_type_hints(params)
    for name in params._fields:
        kind = hints[name]
        if kind is int:
            index.append(LAW_ROWS + 1 + ints)
            ints += 1
        elif kind is float:
            index.append(floats)
            floats += 1
        else:
            raise TypeError(f"{params.__qualname__}.{name}: a law parameter is int or float, not {kind}")
    if LAW_ROWS + 1 + ints > LAW_INT_SLOTS or floats > LAW_FLOAT_SLOTS:
        raise TypeError(
            f"{params.__qualname__}: at most {LAW_INT_SLOTS - LAW_ROWS - 1} int and {LAW_FLOAT_SLOTS} float parameters"
        )
    # a named tuple type made from the record's fields at run time (mypy wants literal names)
    return cast(Any, namedtuple)(f"{params.__name__}Slots", params._fields)(*index)


def split_params(params: NamedTuple) -> tuple[list[int], list[float]]:
    """A ``Params`` record as (ints, floats) in field order, the layout :func:`slots` reads."""
    ints: list[int] = []
    floats: list[float] = []
    hints = get_type_hints(type(params))
    for name in params._fields:
        if hints[name] is int:
            ints.append(int(getattr(params, name)))
        else:
            floats.append(float(getattr(params, name)))
    return ints, floats


@dataclasses.dataclass(frozen=True)
class BalancingLaw:
    """Base class of the laws; see the module docstring for the numbered contract."""

    kind: ClassVar[str] = ""
    n_rows: ClassVar[int] = 1
    needs_reaction: ClassVar[bool] = False
    Params: ClassVar[type]
    # compiled hooks (numba dispatchers), contract 5; None: the law has no such hook
    rows: ClassVar[Any] = None
    after_solve: ClassVar[Any] = None
    after_dynamics: ClassVar[Any] = None

    def validate(self, model: Model, sets: SetTable) -> None:  # contract 3
        pass

    def compile(self, model: Model, sets: SetTable) -> Any:  # contract 4: a Params record
        raise NotImplementedError

    def start_residuals(self, model: Model, q: np.ndarray, sets: SetTable) -> list[float]:  # contract 6
        return []

    def cancelled_static_moment(self, model: Model, q: np.ndarray, sets: SetTable) -> float:  # contract 7
        return 0.0

    def speed_limits(self) -> dict[str, float]:
        """Speed limits (rad/s or m/s) the law's own hardware puts on its joints, beside the model's
        joint limits: a reaction wheel's motor speed. Reported, not enforced."""
        return {}

    @classmethod
    def example(cls) -> Scenario | None:
        """A scenario that uses the law, for the conformance suite; None: the first preset that
        uses it (a plug-in, which no preset uses, returns its own)."""
        return None

    # --- TOML round trip (contract 1) -----------------------------------------------------
    def to_dict(self) -> dict:
        return dataclass_to_dict(self, type=self.kind)

    @classmethod
    def from_dict(cls, d: dict, path: str = "laws") -> BalancingLaw:
        return dataclass_from_dict(cls, d, path, f"a parameter of law '{cls.kind}'", skip=("type",))

    # --- helpers for subclasses -------------------------------------------------------------
    @staticmethod
    def joint_of(model: Model, joint: str, allowed_types: tuple[str, ...], path: str) -> Body:
        if joint not in model.joint_names:
            raise field_error(f"{path}.joint", f"one of {list(model.joint_names)}", joint)
        body = model.joint_body(joint)
        if body.joint.type not in allowed_types:
            raise field_error(f"{path}.joint", f"a {' or '.join(allowed_types)} joint", f"{joint} ({body.joint.type})")
        return body
