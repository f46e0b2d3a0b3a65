"""Greedy selection over a small array of action values, ties counted for random breaking.

NumPy's reductions cost about a microsecond each on a 20-element array, more than the rest of a
Q update; these kernels do the same in a fraction of that.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def best_and_ties(q: np.ndarray) -> tuple[int, int]:
    """Return the first index of the maximum of ``q`` and how many entries equal it.

    A NaN entry is never the maximum (the learner refuses NaN targets, so none should occur).
    """
    best = 0
    ties = 1
    for a in range(1, q.shape[0]):
        if q[a] > q[best]:
            best = a
            ties = 1
        elif q[a] == q[best]:
            ties += 1
    return best, ties


@numba.njit(cache=True)
def nth_best(q: np.ndarray, n: int) -> int:
    """Return the index of the n-th (from 0, in index order) entry equal to the maximum."""
    top = q[0]
    for a in range(1, q.shape[0]):
        if q[a] > top:
            top = q[a]
    seen = 0
    for a in range(q.shape[0]):
        if q[a] == top:
            if seen == n:
                return a
            seen += 1
    return -1


@numba.njit(cache=True)
def largest(q: np.ndarray) -> float:
    """Return the maximum of ``q`` (non-empty)."""
    top = q[0]
    for a in range(1, q.shape[0]):
        if q[a] > top:
            top = q[a]
    return top


@numba.njit(cache=True)
def nearest_best(q: np.ndarray, tolerance: float, preferred: float) -> int:
    """Return the index nearest ``preferred`` among those within ``tolerance`` of the maximum.

    A deterministic tie-break: of the actions whose value is at least ``max(q) - tolerance``,
    the one whose index is closest to ``preferred`` (a real number, e.g. the middle of the
    action set); on equal distances, the lower index.
    """
    floor = largest(q) - tolerance
    best = -1
    best_distance = np.inf
    for a in range(q.shape[0]):
        if q[a] >= floor:
            distance = abs(a - preferred)
            if distance < best_distance:
                best = a
                best_distance = distance
    return best
