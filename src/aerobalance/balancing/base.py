"""The plug-in family of balancing laws and constraint rows (DESIGN §3.4–3.7).

A configuration is a model + balancing laws + a solver. Each law contributes rows to the
task stack A q̇_m = b that the compiled loop solves every step; it never runs Python per
step. A law is data: an integer and a float row of parameters read by the kernel
(``simulate._rows_k``), plus the equations its start must satisfy.

Contract of a law (every law in the registry passes ``tests/test_conformance.py``):

1. ``kind`` is its registry name and TOML ``type``; its parameters are dataclass fields of
   plain types, and ``from_dict(law.to_dict()) == law`` (TOML round trip).
2. ``n_rows`` is the number of task rows it adds.
3. ``validate(model, sets)`` raises :class:`~aerobalance.model.ModelError` naming the field,
   the allowed range and the value when it cannot act on the model.
4. ``compile(model, sets)`` returns ``(ints, floats)``: the kernel code and parameters, at
   most :data:`N_PARAMS` each; the kernel reads nothing else.
5. ``start_residuals(model, q, sets)`` returns the equations (a list of floats, zero when
   met) that the balanced start must satisfy, solved together with the arm (DESIGN §9 D3).
6. ``cancelled_static_moment(model, q, sets)`` is the static moment about the UAV CoG
   (N·m) the law cancels at rest without moving the system CoG (the wheel's, say); the roll
   integrator is preloaded with what is left.
7. A law never mutates the model or its own fields; equal inputs give equal outputs.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

from ..model.core import field_error
from ..model.io import dataclass_from_dict, dataclass_to_dict

N_PARAMS = 6

# kernel row codes
ROW_EE, ROW_STATIC_SLIDER, ROW_PENDULUM, ROW_COG, ROW_WHEEL, ROW_DYNAMIC_SLIDER, ROW_ZRT = range(7)

REGISTRY: dict[str, type["BalancingLaw"]] = {}


def register(cls):
    """Class decorator: add a law to the registry under its ``kind``."""
    REGISTRY[cls.kind] = cls
    return cls


@dataclasses.dataclass(frozen=True)
class BalancingLaw:
    """Base class of the laws; see the module docstring for the numbered contract."""

    kind: ClassVar[str] = ""
    n_rows: ClassVar[int] = 1

    def validate(self, model, sets) -> None:  # contract 3
        pass

    def compile(self, model, sets) -> tuple[list[int], list[float]]:  # contract 4
        raise NotImplementedError

    def start_residuals(self, model, q, sets) -> list[float]:  # contract 5
        return []

    def cancelled_static_moment(self, model, q, sets) -> float:  # contract 6
        return 0.0

    # --- TOML round trip (contract 1) -----------------------------------------------------
    def to_dict(self) -> dict:
        return dataclass_to_dict(self, type=self.kind)

    @classmethod
    def from_dict(cls, d: dict, path: str = "laws") -> "BalancingLaw":
        return dataclass_from_dict(cls, d, path, f"a parameter of law '{cls.kind}'", skip=("type",))

    # --- helpers for subclasses -------------------------------------------------------------
    @staticmethod
    def joint_of(model, joint: str, allowed_types: tuple[str, ...], path: str):
        if joint not in model.joint_names:
            raise field_error(f"{path}.joint", f"one of {list(model.joint_names)}", joint)
        body = model.joint_body(joint)
        if body.joint.type not in allowed_types:
            raise field_error(f"{path}.joint", f"a {' or '.join(allowed_types)} joint", f"{joint} ({body.joint.type})")
        return body


def law_from_dict(d: dict, path: str = "laws") -> BalancingLaw:
    """Build a law from its TOML table (``type`` names the registry entry)."""
    if not isinstance(d, dict) or "type" not in d:
        raise field_error(f"{path}.type", f"one of {sorted(REGISTRY)}", None)
    kind = d["type"]
    if kind not in REGISTRY:
        raise field_error(f"{path}.type", f"one of {sorted(REGISTRY)}", kind)
    return REGISTRY[kind].from_dict(d, path)
