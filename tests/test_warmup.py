"""Compile once and say so (issue 22 item 1): the notice hears exactly the compiles that happen,
and ``aerobalance warmup`` compiles what every preset runs with.

The notice is checked on a toy compiled function in its own file (numba caches only functions
that live in files) with its own cache folder: its first process compiles and must say so, the
second loads it from the cache and must say nothing.
"""

from __future__ import annotations

import os
import subprocess
import sys

from aerobalance import kernel as K
from aerobalance.presets import preset, preset_names
from aerobalance.simulate import simulate
from aerobalance.warmup import warmup

TOY = """
from numba import njit

from aerobalance import jit

jit.ENTRY_POINTS["toy_k"] = ("the toy loop", 1)


@njit(cache=True)
def toy_k(n):
    s = 0.0
    for i in range(n):
        s += i
    return s


print(toy_k(10))
"""


def _run_toy(tmp_path) -> str:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    done = subprocess.run(
        [sys.executable, str(tmp_path / "toy.py")], env=env, capture_output=True, text=True, timeout=300, check=True
    )
    assert done.stdout.strip() == "45.0"
    return done.stderr


def test_a_cold_cache_is_announced_and_a_warm_one_is_not(tmp_path):
    (tmp_path / "toy.py").write_text(TOY)
    cold = _run_toy(tmp_path)
    assert "aerobalance: compiling the toy loop (once, about 1 s" in cold
    assert "aerobalance: compiled in" in cold
    warm = _run_toy(tmp_path)
    assert "compiling" not in warm and "compiled" not in warm


def test_warmup_compiles_the_signature_every_preset_runs_with():
    lines = []
    warmup(report=lines.append)
    assert lines[0].startswith("simulation loop: ready")
    signatures = list(K.run_k.signatures)
    assert signatures
    for name in preset_names():
        simulate(preset(name).replace(duration=0.005))
    assert list(K.run_k.signatures) == signatures  # no preset needed a compile of its own
