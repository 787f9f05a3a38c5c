"""The one compilation policy of every compiled function (numba, cached to disk).

No fast-math: with LLVM free to reassociate, the batch kernel (inlined into a parallel loop)
and the single-run kernel round differently, and a sweep or scan would no longer give the
same bits as the runs it is made of (measured ≈ 15 % per step, not worth that).

Numba keys its disk cache on each source file, not on these options: after changing them,
delete the ``*.nbi``/``*.nbc`` files under ``src/`` or the old machine code is loaded.
"""

from numba import njit

jitted = njit(cache=True)
jitted_parallel = njit(cache=True, parallel=True)
