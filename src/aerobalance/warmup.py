"""Fill numba's disk cache ahead of time (``aerobalance warmup``), e.g. at install or image build.

Each compiled entry point a user can reach is called once on a few steps of ``initial-2r``: the
simulation loop and its statistics (every command that simulates; batches of runs call the same
loop from threads) and, with the ``validation`` extra installed, the MuJoCo replay's controller.
A cold cache compiles them (:class:`aerobalance.jit.CompileNotice` says so); a warm one only
loads them. Every preset and scenario shares these signatures (all the kernels' inputs are
float64/int64 arrays), so one warm-up serves them all.
"""

from __future__ import annotations

import importlib.util
import time

WARMUP_PRESET = "initial-2r"
WARMUP_DURATION = 0.01  # s: ten steps, enough to call every stage of the loop


def targets() -> dict:
    """{name: function that calls it once} for what this installation can run."""
    from .presets import preset
    from .simulate import simulate

    def scenario():
        return preset(WARMUP_PRESET).replace(duration=WARMUP_DURATION)

    out = {"simulation loop": lambda: simulate(scenario())}
    if importlib.util.find_spec("mujoco") is not None:

        def replay():
            from .validation.replay import validate

            validate(scenario())

        out["MuJoCo replay"] = replay
    return out


def warmup(report=print) -> dict[str, float]:
    """Compile or load every entry point of :func:`targets`; ``report`` gets a line per target.

    Returns {target: wall seconds} (a cache load takes well under a second; a compile, tens).
    """
    seconds = {}
    for name, call in targets().items():
        t0 = time.perf_counter()
        call()
        seconds[name] = time.perf_counter() - t0
        report(f"{name}: ready ({seconds[name]:.1f} s)")
    return seconds
