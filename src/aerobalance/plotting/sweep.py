"""Sweep figures: each metric against each swept parameter (one PNG per metric).

With one swept parameter a metric is a curve over it. With more (a grid), the runs that share
the other parameters' values form one curve each, up to :data:`MAX_CURVES` (else a scatter
coloured by the first other parameter).
Runs that did not complete are marked ×, labelled with their termination cause.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from . import PANEL, plt, save

MAX_CURVES = 8
CAUSE_COLOURS = ("red", "black", "magenta", "saddlebrown")  # × markers of runs that ended early


def _numeric(col) -> bool:
    return all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in col)


def _axis(values):
    """Plot positions of a parameter's values and, for non-numbers, their tick labels."""
    if _numeric(values):
        return np.asarray(values, float), None
    labels = list(dict.fromkeys(str(v) for v in values))
    return np.asarray([labels.index(str(v)) for v in values], float), labels


def metric_figure(table: dict, paths, metric: str, title: str = ""):
    """One metric against every swept parameter, one panel per parameter."""
    y = np.asarray([np.nan if v is None else v for v in table[metric]], float)
    term = table["termination"]
    fig, axes = plt.subplots(len(paths), 1, figsize=(PANEL[0], 0.8 * PANEL[1] * max(1.25, len(paths))), squeeze=False)
    fig.suptitle(f"{metric} — sweep {title} ({len(y)} runs)")
    for ax, path in zip(axes[:, 0], paths):
        x, labels = _axis(table[path])
        others = [p for p in paths if p != path]
        keys = [tuple(table[p][i] for p in others) for i in range(len(y))]
        groups = list(dict.fromkeys(keys))
        if len(groups) <= MAX_CURVES:
            for g, key in enumerate(groups):
                idx = np.array([i for i, k in enumerate(keys) if k == key])
                idx = idx[np.argsort(x[idx], kind="stable")]
                label = (
                    ", ".join(f"{p} = {v:g}" if isinstance(v, float) else f"{p} = {v}" for p, v in zip(others, key))
                    or "_"
                )
                ax.plot(x[idx], y[idx], marker="o", ms=4, color=f"C{g}", label=label)
        else:  # too many curves: colour the runs by the first other parameter
            colour, _ = _axis(table[others[0]])
            dots = ax.scatter(x, y, s=14, c=colour, cmap="viridis", alpha=0.8)
            fig.colorbar(dots, ax=ax, label=others[0])
        for c, cause in enumerate(sorted({t for t in term if t != "completed"})):
            idx = [i for i, t in enumerate(term) if t == cause]
            ax.plot(
                x[idx],
                np.nan_to_num(y[idx], nan=np.nanmin(y) if np.isfinite(y).any() else 0.0),
                ls="none",
                marker="x",
                ms=9,
                mew=2,
                color=CAUSE_COLOURS[c % len(CAUSE_COLOURS)],
                label=f"ended: {cause} ({len(idx)})",
            )
        if labels:
            ax.set_xticks(range(len(labels)), labels)
        ax.set_xlabel(path)
        ax.set_ylabel(metric)
        ax.grid(True, alpha=0.3)
        if any(not h.startswith("_") for h in ax.get_legend_handles_labels()[1]):
            ax.legend(fontsize="small", loc="best")
    fig.tight_layout()
    return fig


def _file_stem(metric: str) -> str:
    return re.sub(r"\W+", "_", metric).strip("_")


def sweep_figures(table: dict, paths, metrics, out_dir, title: str = "") -> list[Path]:
    """Write ``<metric>.png`` (``joint_range.qc[1]`` → ``joint_range_qc_1.png``) for every numeric metric."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if not table["run_id"]:
        return []
    files = []
    for metric in metrics:
        if metric in table and _numeric(table[metric]) and any(v is not None for v in table[metric]):
            files.append(save(metric_figure(table, paths, metric, title), out / f"{_file_stem(metric)}.png"))
    return files
