"""The overlay figure of ``aerobalance compare``: the roll of several runs, linear and log |roll|."""

from __future__ import annotations

import numpy as np

from . import decimated, decorate, finish, panels, save


def roll_overlay(results, path=None):
    """Roll (deg) of each run over time: linear, and |roll| on a log scale (they differ by decades).

    The log panel's floor is 1/1000 of the smallest peak, so round-off near t = 0 does not
    stretch it. Returns the figure, or the path when ``path`` is given.
    """
    durations = sorted({r.scenario.run_duration for r in results})
    fig, (lin, log) = panels(2, f"UAV roll, {' / '.join(f'{d:g}' for d in durations)} s runs")
    peaks = []
    for r in results:
        roll = np.degrees(r["roll"])
        lin.plot(*decimated(r.t, roll), label=r.scenario.name)
        log.plot(*decimated(r.t, np.abs(roll)), label=r.scenario.name)
        peaks.append(np.max(np.abs(roll)) if len(roll) else 0.0)
    decorate(lin, "roll φ (deg)", None)
    decorate(log, "|roll φ| (deg), log scale")
    log.set_yscale("log")
    positive = [p for p in peaks if p > 0]
    if positive:
        log.set_ylim(min(positive) * 1e-3, max(positive) * 3)
    lin.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    fig = finish(fig)
    return save(fig, path) if path is not None else fig
