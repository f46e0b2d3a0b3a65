"""Replacing eligibility traces over an approximator's weights, for Watkins' Q(lambda).

A trace ``e`` has the shape of the weights. At each update of Q(s, a) the traces first decay by
``gamma * lambda`` (or are cut to zero when ``a`` was an exploratory action, Watkins' rule), then
the entries of (s, a) are *replaced*: ``e[rows, a] = max(e[rows, a], g)``, where ``rows`` and
``g`` are :meth:`~biped.learning.approximator.Approximator.update_direction` of s. The weights
then move by ``alpha * delta * e``, so every pair visited since the last cut shares the TD error,
the more the more recently it was visited.

Replacing, not accumulating: with wide CMAC tiles and Gaussians, a walk revisits the same
features at every step, and accumulated traces would grow towards ``g / (1 - gamma lambda)``;
with ``alpha = 0.5`` that is an effective step above 1, which overshoots the target. A replaced
trace never exceeds the one-step coefficient ``g``. For binary features (table, CMAC) this is
the textbook replacing trace (Singh and Sutton, 1996); for the Gaussians' graded features it is
the usual generalisation, the larger of the decayed trace and the new coefficient.

Sparse: the traces remember which entries were visited since the last cut (the only ones that
can be non-zero), and decay, move and clip only those, in one compiled call per update
(:meth:`ReplacingTraces.step`). Every other entry of ``e`` is 0, and adding ``scale * 0`` to a
weight leaves it bit for bit as it was, so this is the dense rule's arithmetic exactly, at a cost
that grows with the pairs visited since the last cut, not with the size of the weights.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def _cut(e: np.ndarray, visited: np.ndarray, active: np.ndarray, count: int) -> None:
    """Zero the ``count`` entries ``active`` of the flat traces ``e`` and unmark them."""
    for k in range(count):
        i = active[k]
        e[i] = 0.0
        visited[i] = False


@numba.njit(cache=True)
def _decay(e: np.ndarray, active: np.ndarray, count: int, factor: float) -> None:
    for k in range(count):
        e[active[k]] *= factor


@numba.njit(cache=True)
def _visit(
    e: np.ndarray,
    visited: np.ndarray,
    active: np.ndarray,
    count: int,
    rows: np.ndarray,
    action: int,
    n_actions: int,
    coefficients: np.ndarray,
) -> int:
    """Replace the traces of (rows, action) by max(trace, coefficient); return the new count.

    As NumPy's ``column[rows] = np.maximum(column[rows], coefficients)``: every maximum is of the
    trace before this visit, and a row given twice keeps its last.
    """
    n = rows.shape[0]
    replaced = np.empty(n)
    for j in range(n):
        replaced[j] = max(e[rows[j] * n_actions + action], coefficients[j])
    for j in range(n):
        i = rows[j] * n_actions + action
        e[i] = replaced[j]
        if not visited[i]:
            visited[i] = True
            active[count] = i
            count += 1
    return count


@numba.njit(cache=True)
def _move(
    weights: np.ndarray, e: np.ndarray, active: np.ndarray, count: int, scale: float,
    ceiling: float,
) -> None:  # fmt: skip
    """``weights += scale * e`` at the visited entries, each then lowered to ``ceiling``."""
    for k in range(count):
        i = active[k]
        w = weights[i] + scale * e[i]
        # As np.minimum: a weight at or below the ceiling is kept as it is.
        weights[i] = w if w <= ceiling else ceiling


@numba.njit(cache=True)
def _in_range(
    rows: np.ndarray, coefficients: np.ndarray, action: int, n_rows: int, n_actions: int
) -> bool:
    """Whether the action and every row are in range, one coefficient per row."""
    if not 0 <= action < n_actions or coefficients.shape[0] != rows.shape[0]:
        return False
    for j in range(rows.shape[0]):
        if not 0 <= rows[j] < n_rows:
            return False
    return True


@numba.njit(cache=True)
def _step(
    weights: np.ndarray,
    e: np.ndarray,
    visited: np.ndarray,
    active: np.ndarray,
    count: int,
    keep: bool,
    factor: float,
    rows: np.ndarray,
    action: int,
    n_actions: int,
    coefficients: np.ndarray,
    scale: float,
    ceiling: float,
) -> int:
    """Decay (``keep``) or cut, visit, move and clip, in one call; return the new count, or
    -1 (nothing changed) if a row or the action is out of range."""
    if not _in_range(rows, coefficients, action, e.shape[0] // n_actions, n_actions):
        return -1
    if keep:
        _decay(e, active, count, factor)
    else:
        _cut(e, visited, active, count)
        count = 0
    count = _visit(e, visited, active, count, rows, action, n_actions, coefficients)
    _move(weights, e, active, count, scale, ceiling)
    return count


class ReplacingTraces:
    """Eligibility traces of the shape of the weights, replaced at each visit.

    Parameters
    ----------
    shape
        The weights' shape, (n_features, n_actions).
    """

    def __init__(self, shape: tuple[int, int]) -> None:
        self._e = np.zeros(shape)
        self._flat = self._e.reshape(-1)
        self._visited = np.zeros(self._flat.shape[0], dtype=np.bool_)
        self._active = np.empty(self._flat.shape[0], dtype=np.int64)
        self._count = 0
        self._weights: np.ndarray | None = None
        self._weights_flat = self._flat

    @property
    def e(self) -> np.ndarray:
        """Shape (n_features, n_actions): the traces, a read-only view."""
        view = self._e.view()
        view.flags.writeable = False
        return view

    @property
    def active(self) -> bool:
        """Whether any trace may be non-zero (False right after :meth:`clear`)."""
        return self._count > 0

    @property
    def n_visited(self) -> int:
        """The (feature, action) entries visited since the last cut: those that may be non-zero."""
        return self._count

    def clear(self) -> None:
        """Cut every trace to zero (an exploratory action, or the end of an episode)."""
        _cut(self._flat, self._visited, self._active, self._count)
        self._count = 0

    def decay(self, factor: float) -> None:
        """Multiply every trace by ``factor`` (gamma * lambda), in [0, 1]."""
        _decay(self._flat, self._active, self._count, float(factor))

    def visit(self, rows: np.ndarray, action: int, coefficients: np.ndarray) -> None:
        """Replace the traces of ``action`` at ``rows`` by ``max(trace, coefficients)``."""
        rows, coefficients = self._checked(rows, coefficients)
        if not _in_range(rows, coefficients, int(action), *self._e.shape):
            raise self._out_of_range(rows, action)
        self._count = _visit(
            self._flat, self._visited, self._active, self._count, rows, int(action),
            self._e.shape[1], coefficients,
        )  # fmt: skip

    def step(
        self,
        weights: np.ndarray,
        greedy: bool,
        factor: float,
        rows: np.ndarray,
        action: int,
        coefficients: np.ndarray,
        scale: float,
        ceiling: float,
    ) -> None:
        """One traced update of ``weights`` (changed in place, C-contiguous, of the traces'
        shape): decay by ``factor`` after a ``greedy`` action (cut the traces after an
        exploratory one), :meth:`visit` (rows, action), add ``scale * e`` and lower every weight
        it changed to ``ceiling`` (+inf: no ceiling)."""
        if weights is not self._weights:
            if weights.shape != self._e.shape or not weights.flags.c_contiguous:
                raise ValueError(
                    f"weights must be C-contiguous of the traces' shape {self._e.shape}, "
                    f"got shape {weights.shape}"
                )
            self._weights, self._weights_flat = weights, weights.reshape(-1)
        # Rows and coefficients as the approximators make them (int64, float64, 1-D): the
        # kernel checks their range and lengths.
        count = _step(
            self._weights_flat, self._flat, self._visited, self._active, self._count,
            bool(greedy), float(factor), rows, int(action), self._e.shape[1], coefficients,
            float(scale), float(ceiling),
        )  # fmt: skip
        if count < 0:
            raise self._out_of_range(rows, action)
        self._count = count

    def _checked(
        self, rows: np.ndarray, coefficients: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        rows = np.asarray(rows, dtype=np.int64)
        coefficients = np.asarray(coefficients, dtype=np.float64)
        if rows.ndim != 1 or coefficients.shape != rows.shape:
            raise ValueError(
                f"rows and coefficients must be 1-D of one length, got shapes {rows.shape} "
                f"and {coefficients.shape}"
            )
        return rows, coefficients

    def _out_of_range(self, rows: np.ndarray, action: int) -> ValueError:
        n_rows, n_actions = self._e.shape
        return ValueError(
            f"rows must be in [0, {n_rows}) and action in [0, {n_actions}), "
            f"got rows {rows} and action {action}"
        )
