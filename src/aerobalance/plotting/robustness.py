"""The figures of ``aerobalance robustness``: the spread of each configuration's max |roll| per
condition (box plots, log scale) and the ranking with its bootstrap intervals."""

from __future__ import annotations

import numpy as np

from . import finish, panels, save


def roll_boxes(groups, path=None):
    """One panel per condition: a box per configuration of its completed runs' max |roll|."""
    conditions = list(dict.fromkeys(g.condition for g in groups))
    fig, axes = panels(len(conditions), "max |roll| over the seeds, per condition", sharex=False)
    for ax, condition in zip(axes, conditions):
        members = [g for g in groups if g.condition == condition]
        data = [
            [r for r, t in zip(g.table["max_abs_roll_deg"], g.table["termination"]) if t == "completed"] or [np.nan]
            for g in members
        ]
        ax.boxplot(data, whis=(5, 95), showfliers=True)
        ax.set_xticks(range(1, len(members) + 1), [g.config for g in members], rotation=40, ha="right", fontsize=8)
        ax.set_yscale("log")
        ax.set_ylabel("max |roll| (deg), log")
        ax.set_title(condition, fontsize=10)
        ax.grid(True, axis="y", alpha=0.3)
    fig = finish(fig)
    return save(fig, path) if path is not None else fig


def ranking_figure(rows, path=None):
    """Per condition, the median max |roll| of each configuration in rank order, with its
    bootstrap interval; hollow markers and the label's share: not every run completed (no marker:
    none did)."""
    conditions = list(dict.fromkeys(r["condition"] for r in rows))
    fig, axes = panels(len(conditions), "ranking by median max |roll| (bootstrap interval)", sharex=False)
    for ax, condition in zip(axes, conditions):
        ranked = [r for r in rows if r["condition"] == condition]
        y = np.arange(len(ranked))
        med = np.array([r["roll_median_deg"] for r in ranked])
        err = np.array([[m - r["median_ci_low"], r["median_ci_high"] - m] for m, r in zip(med, ranked)]).T
        complete = np.array([r["completed_share"] == 1.0 for r in ranked])
        ax.errorbar(med[complete], y[complete], xerr=err[:, complete], fmt="o", color="C0", capsize=3)
        if (~complete).any():
            ax.errorbar(
                med[~complete], y[~complete], xerr=err[:, ~complete], fmt="o", mfc="none", color="C3", capsize=3
            )
        labels = [
            f"{r['rank']}. {r['configuration']}"
            + ("" if r["completed_share"] == 1.0 else f" ({100 * r['completed_share']:.0f} % completed)")
            for r in ranked
        ]
        ax.set_yticks(y, labels, fontsize=8)
        ax.invert_yaxis()
        ax.set_xscale("log")
        ax.set_xlabel("median max |roll| (deg), log")
        ax.set_title(condition, fontsize=10)
        ax.grid(True, axis="x", alpha=0.3)
    fig = finish(fig)
    return save(fig, path) if path is not None else fig
