"""The figure of ``aerobalance optimize``: the trials, the chosen design and the base scenario.

Several objectives: the first two against each other, with the Pareto front. One objective: it
and each constrained metric (with its bounds) against each variable.
"""

from __future__ import annotations

from . import decorate, finish, panels, save


def design_figure(outcome, path=None):
    """Infeasible trials (a broken constraint or a run that did not complete) are grey crosses."""
    spec = outcome.spec
    objectives = [o.metric for o in spec.objectives]
    many = len(objectives) > 1
    if many:
        grid = [(objectives[0], objectives[1])]
    else:
        ys = list(dict.fromkeys(objectives + [c.metric for c in spec.constraints]))
        grid = [(v.path, y) for v in spec.variables for y in ys if y != v.path]
    fig, axes = panels(len(grid), f"{spec.name}: {len(outcome.trials)} trials ({spec.sampler})", sharex=False)
    groups = (
        ([t for t in outcome.trials if not t.feasible], dict(marker="x", color="0.6", ls="", label="infeasible")),
        ([t for t in outcome.trials if t.feasible], dict(marker="o", color="C0", ls="", ms=4, label="feasible")),
    )
    for ax, (x, y) in zip(axes, grid):

        def point(t, x=x, y=y):
            return outcome.value(t, x), outcome.value(t, y)

        for trials, style in groups:
            pts = [p for p in map(point, trials) if None not in p]
            if pts:
                ax.plot(*zip(*pts), **style)
        if many and outcome.pareto:
            ax.plot(*zip(*sorted(map(point, outcome.pareto))), "-", color="C3", label="Pareto front")
        for c in spec.constraints:
            for bound in (c.min, c.max):
                if c.metric == y and bound is not None:
                    ax.axhline(bound, color="C3", ls="--", lw=1, label=f"constraint {bound:g}")
        if outcome.chosen is not None:
            ax.plot(*point(outcome.chosen), "*", color="C3", ms=14, label="chosen")
        if None not in point(outcome.base):
            ax.plot(*point(outcome.base), "D", color="k", ms=7, label="base (the study's defaults)")
        if any(v.log and v.path == x for v in spec.variables):
            ax.set_xscale("log")
        decorate(ax, y, x, legend=True)
    fig = finish(fig)
    return save(fig, path) if path is not None else fig
