"""The plug-in law of docs/extending.md, loaded from the page itself: its Python block is written to
a module of its own (numba caches compiled code by source file) and imported, as a user would."""

import importlib.util
import re
import sys
from pathlib import Path

PAGE = Path(__file__).parents[1] / "docs" / "extending.md"
MODULE = "aerobalance_docs_plugin_law"


def extending_section(title: str) -> list[str]:
    """The Python blocks of one ``## title`` section of docs/extending.md (to the next ``## ``)."""
    section = PAGE.read_text().split(f"\n## {title}\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, flags=re.S)


def load_docs_plugin(tmp_dir: Path):
    """Import the page's plug-in law (registering it); the same module on every call."""
    if MODULE in sys.modules:
        return sys.modules[MODULE]
    (block,) = extending_section("Adding a balancing law")
    path = Path(tmp_dir) / f"{MODULE}.py"
    path.write_text(block)
    spec = importlib.util.spec_from_file_location(MODULE, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[MODULE] = module
    spec.loader.exec_module(module)
    return module
