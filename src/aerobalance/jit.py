"""The one compilation policy of every compiled function (numba, cached to disk).

No fast-math: with LLVM free to reassociate, the batch kernel (inlined into a parallel loop)
and the single-run kernel round differently, and a sweep or scan would no longer give the
same bits as the runs it is made of (measured ≈ 15 % per step, not worth that).

Numba keys a function's disk cache on its own source file only: a cached loop would keep the
machine code of a stage or law whose file changed since. So the cache lives in a folder named
after a hash of every source file of compiled code (:data:`COMPILED_SOURCES`): any change to
one of them compiles afresh, into a new folder. ``NUMBA_CACHE_DIR``, when set, is used as given.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba
from numba import njit

PACKAGE = Path(__file__).parent
# the files whose code or constants end up in compiled functions
COMPILED_SOURCES = ("jit.py", "layout.py", "run_data.py", "linalg.py", "kinematics.py", "dynamics.py", "stages.py",
                    "kernel.py", "model/compiled.py", "balancing/*.py")


def source_stamp() -> str:
    """A hash of the compiled code's sources (16 hex digits)."""
    h = hashlib.sha256()
    for pattern in COMPILED_SOURCES:
        for path in sorted(PACKAGE.glob(pattern)):
            h.update(path.relative_to(PACKAGE).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()[:16]


def cache_dir() -> Path:
    """Where the compiled code is cached: ``$NUMBA_CACHE_DIR``, else a per-source-hash folder under
    ``$XDG_CACHE_HOME`` (default ``~/.cache``)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"])
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "aerobalance" / "numba" / source_stamp()


numba.config.CACHE_DIR = str(cache_dir())

# nogil: batches of runs (the workspace scans) run in plain threads, one run per call, so a
# batch gives the bits of its single runs by construction and no parallel variant is compiled
jitted = njit(cache=True, nogil=True)
# Everything the step loop calls — its stages, the laws' hooks, the kinematics, dynamics and
# linear algebra kernels — allocates nothing and works on arrays that run_k owns and keeps alive.
# Compiled without numba's reference counting, a field taken from Data or an array passed on
# costs nothing: with it, each is an atomic incref/decref pair that LLVM cannot prune across
# branches (measured: a two-line stage 1.4 µs per call with it, 0.7 ns without).
no_alloc = njit(cache=True, nogil=True, _nrt=False)
# The stages and the laws' hooks take Data (a tuple of some 60 arrays) by value: marked for LLVM
# to inline into the step loop, none is a call that copies it (without: the step ≈ 1.5× slower).
# Neither is called from Python: no wrapper that boxes Data is compiled (a third of the compile time).
stage = njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True)
no_wrapper = njit(cache=True, nogil=True, no_cpython_wrapper=True)  # compiled code's own helpers
