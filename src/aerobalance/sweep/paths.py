"""The path language of sweeps: a field of a scenario's dict form, ``"model.bodies.battery.joint.origin[1]"``.

The same paths name a run's metrics: :func:`flatten` turns a summary into its scalar leaves by path
(``max_joint_speed.q1``, ``joint_range.qc[1]``).
"""

from __future__ import annotations

import copy
import difflib
import re

from ..model import field_error

_SEGMENT = re.compile(r"^([^\[\]]+)((?:\[\d+\])*)$")


def parse_path(path: str, field: str = "path") -> tuple:
    """``"model.bodies.battery.joint.origin[1]"`` → ``("model", "bodies", …, "origin", 1)``."""
    if not isinstance(path, str) or not path:
        raise field_error(field, "a dotted path such as 'controller.roll.kp'", path)
    tokens = []
    for segment in path.split("."):
        m = _SEGMENT.match(segment)
        if not m:
            raise field_error(field, "dotted keys with optional [index] suffixes", path)
        tokens.append(m.group(1))
        tokens += [int(i) for i in re.findall(r"\[(\d+)\]", m.group(2))]
    return tuple(tokens)


def walk(d, tokens, path: str, field: str):
    """The container holding the addressed field, and its key; errors name the nearest keys."""
    node, where = d, ""
    for i, tok in enumerate(tokens):
        last = i == len(tokens) - 1
        if isinstance(tok, int):
            if not isinstance(node, list) or tok >= len(node):
                n = len(node) if isinstance(node, list) else 0
                raise field_error(field, f"a valid index ({where} has {n} items)", path)
        elif not isinstance(node, dict) or tok not in node:
            keys = sorted(node) if isinstance(node, dict) else []
            near = difflib.get_close_matches(tok, keys, n=3, cutoff=0.5)
            hint = f"nearest: {', '.join(near)}; " if near else ""
            raise field_error(
                field,
                f"a field of the base scenario ('{tok}' is not in "
                f"{where or 'the scenario'}; {hint}valid: {', '.join(keys) or 'none'})",
                path,
            )
        if last:
            return node, tok
        node = node[tok]
        where = f"{where}[{tok}]" if isinstance(tok, int) else (f"{where}.{tok}" if where else tok)


def kind(value) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list) and all(not isinstance(v, (dict, list)) for v in value):
        return f"a list of {len(value)}"
    return "a table"


def same_kind(current, value) -> bool:
    if kind(current) != kind(value):
        return False
    return not isinstance(value, list) or all(kind(a) == kind(b) for a, b in zip(current, value))


def applied(d: dict, values: dict) -> dict:
    """A deep copy of the dict ``d`` with ``{path: value}`` written into it (lists for tuples)."""
    d = copy.deepcopy(d)
    for path, value in values.items():
        node, key = walk(d, parse_path(path), path, "path")
        node[key] = list(value) if isinstance(value, (list, tuple)) else value
    return d


def flatten(summary: dict, prefix: str = "") -> dict:
    """Scalar leaves of a summary by path: ``max_joint_speed.q1``, ``joint_range.qc[1]``."""
    out = {}
    for k, v in summary.items():
        name = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            out.update(flatten(v, name))
        elif isinstance(v, list):
            out.update({f"{name}[{i}]": x for i, x in enumerate(v) if not isinstance(x, (list, dict))})
        else:
            out[name] = v
    return out
