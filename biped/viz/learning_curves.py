"""Learning curves as in the seed's figures: walking time per trial, one curve per seed.

Plain data in (lists of per-trial walking times), PNG files out, with Matplotlib's Agg backend.
"""

from __future__ import annotations

import os
import textwrap
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot_learning_curves(
    panels: Sequence[tuple[str, Sequence[Sequence[float]]]],
    path: str | os.PathLike[str],
    success_walk_s: float = 100.0,
    title: str = "",
) -> Path:
    """One panel per (label, curves); each curve is one seed's walking time per trial.

    Parameters
    ----------
    panels : sequence of (str, sequence of sequence of float)
        The label of each panel and its curves (s per trial, trial 1 first).
    path : path
        PNG file to write.
    success_walk_s : float
        The success criterion, drawn as a dashed line (s).
    title : str
        Figure title.

    Titles are wrapped to their width: a panel's label to 52 characters, the figure's title to
    52 a column (labels of study variants run to 100 characters and more). At most four panels
    a row.
    """
    n = len(panels)
    cols = min(n, 4)
    rows = -(-n // cols)
    labels = [textwrap.fill(label, 52) for label, _ in panels]
    title = textwrap.fill(title, 52 * cols)
    label_lines = max(label.count("\n") + 1 for label in labels)
    title_lines = title.count("\n") + 1 if title else 0
    fig, axes = plt.subplots(
        rows, cols, figsize=(4.2 * cols, (3.0 + 0.16 * label_lines) * rows + 0.2 * title_lines),
        sharey=True, squeeze=False,
    )  # fmt: skip
    flat_axes = axes.ravel()
    for ax, label, (_, curves) in zip(flat_axes, labels, panels, strict=False):
        for curve in curves:
            trials = range(1, len(curve) + 1)
            ax.plot(trials, curve, lw=0.9, marker=".", ms=2.5, alpha=0.8)
        ax.axhline(success_walk_s, color="k", ls="--", lw=0.7)
        ax.set_title(label, fontsize=9)
        ax.set_xlabel("trial")
        ax.grid(alpha=0.3)
    for ax in flat_axes[n:]:
        ax.set_visible(False)
    for row in axes:
        row[0].set_ylabel("walking time (s)")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path
