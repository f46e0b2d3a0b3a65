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
"""

from __future__ import annotations

import numpy as np


class ReplacingTraces:
    """Eligibility traces of the shape of the weights, replaced at each visit.

    Parameters
    ----------
    shape
        The weights' shape, (n_features, n_actions).
    """

    def __init__(self, shape: tuple[int, int]) -> None:
        self.e = np.zeros(shape)
        self._any = False

    @property
    def active(self) -> bool:
        """Whether any trace may be non-zero (False right after :meth:`clear`)."""
        return self._any

    def clear(self) -> None:
        """Cut every trace to zero (an exploratory action, or the end of an episode)."""
        if self._any:
            self.e.fill(0.0)
            self._any = False

    def decay(self, factor: float) -> None:
        """Multiply every trace by ``factor`` (gamma * lambda), in [0, 1]."""
        if self._any:
            self.e *= factor

    def visit(self, rows: np.ndarray, action: int, coefficients: np.ndarray) -> None:
        """Replace the traces of ``action`` at ``rows`` by ``max(trace, coefficients)``."""
        column = self.e[:, action]
        column[rows] = np.maximum(column[rows], coefficients)
        self._any = True
