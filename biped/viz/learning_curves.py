"""Learning curves as in the seed's figures: walking time per trial, one curve per seed.

Plain data in (lists of per-trial walking times), PNG files out, with Matplotlib's Agg backend.
"""

from __future__ import annotations

import os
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
    """
    n = len(panels)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.2), sharey=True, squeeze=False)
    for ax, (label, curves) in zip(axes[0], panels, strict=True):
        for curve in curves:
            trials = range(1, len(curve) + 1)
            ax.plot(trials, curve, lw=0.9, marker=".", ms=2.5, alpha=0.8)
        ax.axhline(success_walk_s, color="k", ls="--", lw=0.7)
        ax.set_title(label, fontsize=10)
        ax.set_xlabel("trial")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("walking time (s)")
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path
