"""A table of Q values over a regular grid of cells on the state box.

Each dimension k of the box ``[lower_k, upper_k]`` is cut into ``n_cells[k]`` cells of equal
width; a state falls in exactly one cell, and every cell holds one value per action. States
outside the box are clipped to it, so they fall in the edge cells (a state at ``upper_k`` lies in
the last cell). The table is the baseline approximator: no generalisation between cells.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numba
import numpy as np
from numpy.typing import ArrayLike

from biped.learning.approximator import (
    Approximator,
    check_finite,
    check_step_size,
    check_target,
    check_weight_count,
    per_dimension,
)


@numba.njit(cache=True)
def table_cell(state: np.ndarray, box: np.ndarray, n_cells: np.ndarray) -> int:
    """Return the flat (C-order) index of the cell holding ``state``, or -1 if it is not finite.

    ``box`` has shape (3, dim), its rows the lower corner, the upper corner and the inverse
    cell width (one array rather than three: each argument costs a tenth of a microsecond).
    Coordinates are clipped to ``[0, n_cells[k] - 1]``, which clips the state to the box.
    """
    index = 0
    for k in range(state.shape[0]):
        x = state[k]
        if not math.isfinite(x):
            return -1
        # Clip in floating point before the cast, so that a huge state cannot overflow it.
        u = min(max((x - box[0, k]) * box[2, k], 0.0), n_cells[k] - 1.0)
        index = index * n_cells[k] + int(math.floor(u))
    return index


@numba.njit(cache=True)
def table_update(
    state: np.ndarray,
    box: np.ndarray,
    n_cells: np.ndarray,
    weights: np.ndarray,
    action: int,
    target: float,
    step_size: float,
) -> float:
    """Move the cell's Q(state, action) by ``step_size`` of the error; return the error.

    Returns NaN (and changes nothing) if the state is not finite.
    """
    cell = table_cell(state, box, n_cells)
    if cell < 0:
        return np.nan
    error = target - weights[cell, action]
    weights[cell, action] += step_size * error
    return error


class TableApproximator(Approximator):
    """Q values held in a grid of cells, one value per cell and action.

    Parameters
    ----------
    lower, upper
        Shape (dim,): the state box. States outside it are clipped into the edge cells.
    n_actions
        The number of discrete actions.
    n_cells
        A scalar or shape (dim,): the number of cells along each dimension, >= 1.
    initial_value
        Q everywhere before learning.
    """

    kind = "table"

    def __init__(
        self,
        lower: ArrayLike,
        upper: ArrayLike,
        n_actions: int,
        n_cells: ArrayLike = 10,
        initial_value: float = 0.0,
    ) -> None:
        super().__init__(lower, upper, n_actions)
        self.n_cells = per_dimension("n_cells", n_cells, self.dim, np.int64)
        if np.any(self.n_cells < 1):
            raise ValueError(f"n_cells must be >= 1 in every dimension, got {self.n_cells}")
        n_rows = math.prod(int(n) for n in self.n_cells)
        check_weight_count("n_cells", n_rows, self.n_actions, "use fewer cells")
        self.cell_width = (self.upper - self.lower) / self.n_cells
        self._box = np.stack([self.lower, self.upper, 1.0 / self.cell_width])
        self._weights = np.empty((n_rows, self.n_actions))
        self.reset(initial_value)

    def cell(self, state: ArrayLike) -> int:
        """Return the flat index of the cell (row of :attr:`weights`) that holds ``state``."""
        state = self._check_state(state)
        index = table_cell(state, self._box, self.n_cells)
        if index < 0:
            raise self._refuse_state(state)
        return index

    def values(self, state: ArrayLike) -> np.ndarray:
        """Return Q(state, a) for every action a, shape (n_actions,), a new array."""
        return self._weights[self.cell(state)].copy()

    def update(self, state: ArrayLike, action: int, target: float, step_size: float) -> float:
        """Move the cell's Q(state, action) by ``step_size * (target - Q)``; return the error."""
        action = self.check_action(action)
        check_target(target)
        check_step_size(step_size)
        state = self._check_state(state)
        error = table_update(
            state, self._box, self.n_cells, self._weights, action, float(target), float(step_size)
        )
        if math.isnan(error):
            raise self._refuse_state(state)
        return error

    def update_direction(self, state: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The state's one cell, coefficient 1 (see :meth:`Approximator.update_direction`)."""
        return np.array([self.cell(state)], dtype=np.int64), np.ones(1)

    def weight_ceiling(self, max_value: float) -> float:
        """A cell's weight is its Q: the ceiling is ``max_value``."""
        return float(max_value)

    def reset(self, initial_value: float) -> None:
        """Set every cell's value of every action to ``initial_value``."""
        self._weights.fill(check_finite("initial_value", initial_value))

    def state_dict(self) -> dict[str, np.ndarray]:
        """Every array needed to rebuild this table exactly."""
        state = self._box_state_dict()
        state["n_cells"] = self.n_cells.copy()
        return state

    @classmethod
    def from_state_dict(cls, state: Mapping[str, np.ndarray]) -> TableApproximator:
        """Rebuild a table from :meth:`state_dict`'s output."""
        table = cls(state["lower"], state["upper"], int(state["n_actions"]), state["n_cells"])
        table._load_weights(state["weights"])
        return table
