"""The shape of the compiled code (docs/extending.md): a generated law dispatch that is current,
and stages small enough to read — no compiled function over 120 lines."""

import ast
from pathlib import Path

import aerobalance
from aerobalance.balancing.registry import DISPATCH_FILE, dispatch_source

SRC = Path(aerobalance.__file__).parent
MAX_COMPILED_LINES = 120


def test_the_law_dispatch_is_generated_from_the_table():
    assert DISPATCH_FILE.read_text() == dispatch_source(), (
        "balancing/dispatch.py is stale: run python -m aerobalance.balancing.registry"
    )


def compiled_functions():
    for path in sorted(SRC.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef) and any(
                getattr(dec, "id", getattr(dec, "attr", ""))
                in ("jitted", "no_alloc", "stage", "no_wrapper", "law_hook", "law_hook_after")
                for dec in node.decorator_list
            ):
                yield path.relative_to(SRC), node


def test_no_compiled_function_is_over_120_lines():
    functions = list(compiled_functions())
    assert len(functions) > 30  # the scan sees the stages, the laws and the kinematics
    lengths = {f"{path}:{node.name}": node.end_lineno - node.lineno + 1 for path, node in functions}
    longest = max(lengths, key=lengths.get)
    print(f"longest compiled function: {longest}, {lengths[longest]} lines")
    assert lengths[longest] <= MAX_COMPILED_LINES, longest
