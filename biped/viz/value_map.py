"""A map of a learned Q function over two state variables, for teaching.

Left: the state value ``V(s) = max_a Q(s, a)``. With optimistic initial values (Q = 0, rewards
<= 0) a state whose every action is untried keeps V = 0, and the map shows, in the negative
values, where learning found that every choice tried so far fails. Right: where the greedy
policy would place the foot, the mean of the best actions' end positions (ties averaged).
Given the touchdown states a run visited, a third panel plots the greedy end position at each
of them against its hip speed, with the least-squares line of
:func:`~biped.experiments.state_use.placement_slope` and its slope: whether the agent puts the
foot further ahead the faster it goes, over the states it met rather than a slice of the box.
With speed commands it also draws the slope at a fixed command
(:func:`~biped.experiments.state_use.partial_placement_slope`), the line of the fitted plane at
the middle command.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def value_grid(
    values: Callable[[np.ndarray], np.ndarray],
    lower: Sequence[float],
    upper: Sequence[float],
    axes: tuple[int, int],
    fixed: Sequence[float],
    n: int = 60,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Q over an ``n`` x ``n`` grid of state variables ``axes``; the others held at ``fixed``.

    Returns the two grid coordinates (n,) and (n,) and Q of shape (n, n, n_actions), indexed
    [j (second axis), i (first axis), action].
    """
    i, j = axes
    xs = np.linspace(lower[i], upper[i], n)
    ys = np.linspace(lower[j], upper[j], n)
    state = np.array(fixed, dtype=float)
    rows = []
    for y in ys:
        row = []
        for x in xs:
            state[i], state[j] = x, y
            row.append(values(state))
        rows.append(row)
    return xs, ys, np.array(rows)


def plot_value_map(
    values: Callable[[np.ndarray], np.ndarray],
    lower: Sequence[float],
    upper: Sequence[float],
    state_names: Sequence[str],
    action_end_m: Sequence[float],
    path: str | os.PathLike[str],
    axes: tuple[int, int] = (0, 1),
    fixed: Sequence[float] | None = None,
    title: str = "",
    action_label: str = "swing end ahead of the hip (m)",
    visited: tuple[np.ndarray, np.ndarray, float, float] | None = None,
    partial: tuple[float, float, float, float] | None = None,
) -> Path:
    """Write the value map of a Q function (see the module docstring) to a PNG file.

    Parameters
    ----------
    values : callable
        ``values(state) -> Q(state, .)`` of shape (n_actions,).
    lower, upper : sequence of float
        The state box.
    state_names : sequence of str
        Axis labels, with units.
    action_end_m : sequence of float
        The swing end position of each action (m).
    path : path
        PNG file to write.
    axes : tuple of int
        Which two state variables span the map.
    fixed : sequence of float, optional
        Values of all state variables (those on ``axes`` are overwritten); the box's centre by
        default.
    title : str
        The figure's title.
    action_label : str
        What ``action_end_m`` measures, with its unit (the placement colour bar's label).
    visited : tuple, optional
        ``(hip_speed_mps, greedy_end_m, slope_s, intercept_m)``: the visited touchdown states'
        hip speeds and greedy end positions (arrays of one length) and the fitted line; draws
        the third panel.
    partial : tuple, optional
        ``(slope_s, command_slope_s, intercept_m, command_mps)``: with speed commands, the
        fitted plane ``end = intercept + slope * v + command_slope * v_d``
        (:func:`~biped.experiments.state_use.partial_placement_slope`), drawn in the third
        panel as its line at the command ``command_mps`` (command_slope NaN: the line itself).
    """
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    fixed = (lower + upper) / 2 if fixed is None else np.asarray(fixed, float)
    xs, ys, q = value_grid(values, lower, upper, axes, fixed)
    v = q.max(axis=2)
    best = np.isclose(q, v[..., None], rtol=0.0, atol=1e-12)
    ends = np.asarray(action_end_m, float)
    placement = (best * ends).sum(axis=2) / best.sum(axis=2)

    n_panels = 2 if visited is None else 3
    fig, axs = plt.subplots(1, n_panels, figsize=(5 * n_panels, 4))
    ax1, ax2 = axs[0], axs[1]
    extent = (xs[0], xs[-1], ys[0], ys[-1])
    im1 = ax1.imshow(v, origin="lower", extent=extent, aspect="auto", cmap="viridis", vmax=0.0)
    fig.colorbar(im1, ax=ax1, label="V(s) = max_a Q(s, a)")
    ax1.set_title("state value (0: nothing tried has failed yet)", fontsize=10)
    im2 = ax2.imshow(placement, origin="lower", extent=extent, aspect="auto", cmap="coolwarm")
    fig.colorbar(im2, ax=ax2, label=action_label)
    ax2.set_title("greedy foot placement (mean over tied best actions)", fontsize=10)
    others = [k for k in range(len(lower)) if k not in axes]
    held = ", ".join(f"{state_names[k]} = {fixed[k]:.2f}" for k in others)
    for ax in (ax1, ax2):
        ax.set_xlabel(state_names[axes[0]])
        ax.set_ylabel(state_names[axes[1]])
    if visited is not None:
        speed, end, slope_s, intercept_m = visited
        speed, end = np.asarray(speed, float), np.asarray(end, float)
        ax3 = axs[2]
        ax3.plot(speed, end, ".", ms=3, alpha=0.4, color="tab:blue", label="visited touchdowns")
        if len(speed) and np.isfinite(slope_s):
            line = np.array([speed.min(), speed.max()])
            ax3.plot(line, intercept_m + slope_s * line, "-", color="tab:red",
                     label=f"fit: slope {slope_s:+.3f} s")  # fmt: skip
        if len(speed) and partial is not None and np.isfinite(partial[0]):
            b, c, a, command = partial
            at = a + (0.0 if np.isnan(c) else c * command)
            line = np.array([speed.min(), speed.max()])
            fixed_label = f"fit at a fixed command ({command:.2f} m/s): slope {b:+.3f} s"
            ax3.plot(line, at + b * line, "--", color="tab:green", label=fixed_label)
        ax3.set_xlabel("hip speed at the touchdown (m/s)")
        ax3.set_ylabel(f"greedy {action_label}")
        ax3.set_title(f"greedy placement at the {len(speed)} visited states", fontsize=10)
        ax3.legend(fontsize=8, loc="best")
    fig.suptitle(f"{title}  ({held})" if title and held else title or held, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
