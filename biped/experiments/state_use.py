"""Does a learned agent use its state? The greedy end position against the hip speed.

A foot-placement agent that has learned something about walking puts the foot further ahead
the faster the hip moves (Raibert's rule and the capture point both do). An agent that learned a
constant, or a tie of a few actions everywhere, does not. :func:`placement_slope` measures it:
over the touchdown states an agent visited, the least-squares slope of its greedy end position
against the hip speed ``v_hip_x+`` (state component 0), in metres of end position per m/s of
speed, that is seconds. A positive slope is the physically sensible direction.

The greedy end position at a state is the mean of the end positions of the actions tied for the
best value there (within :data:`TIE_TOLERANCE`): the expected end position under the uniform
tie-break that learning uses, and a deterministic number.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from biped.tasks.actions import ActionSet

#: Action values within this of the best are tied (far above round-off, far below one update).
TIE_TOLERANCE = 1e-9

#: Slopes within this of 0 (s) are round-off of a fit to an almost constant placement.
FLAT_SLOPE_S = 1e-9

#: The state component that is the hip speed (m/s).
HIP_SPEED_INDEX = 0


@dataclass(frozen=True)
class PlacementSlope:
    """The fitted line ``end = intercept + slope * v_hip`` over the visited states.

    Attributes
    ----------
    slope_s : float
        d(greedy end position) / d(hip speed), m per m/s = s; NaN with fewer than two distinct
        speeds.
    intercept_m : float
        The fitted end position at zero speed (m).
    n_states : int
        States fitted.
    speed_range_mps : tuple of float
        The lowest and highest hip speed among them (m/s).
    """

    slope_s: float
    intercept_m: float
    n_states: int
    speed_range_mps: tuple[float, float]


def greedy_end_positions(
    values: Callable[[np.ndarray], np.ndarray], actions: ActionSet, states: ArrayLike
) -> np.ndarray:
    """The greedy end position (m) at each state, ties averaged (see the module).

    Parameters
    ----------
    values
        Q of all actions at a state, for example ``QLearner.values``.
    actions
        What each action index means.
    states
        Shape (n, dim).
    """
    ends = np.array([actions.swing(a).end_ahead_of_hip_m for a in range(actions.n_actions)])
    out = np.empty(len(states))
    for i, state in enumerate(np.asarray(states, dtype=np.float64)):
        q = np.asarray(values(state))
        out[i] = ends[q >= q.max() - TIE_TOLERANCE].mean()
    return out


def placement_slope(
    values: Callable[[np.ndarray], np.ndarray], actions: ActionSet, states: ArrayLike
) -> PlacementSlope:
    """Fit the greedy end position against the hip speed over ``states`` (shape (n, dim))."""
    states = np.asarray(states, dtype=np.float64)
    if states.ndim != 2:
        raise ValueError(f"states must have shape (n, dim), got {states.shape}")
    if states.shape[0] == 0:
        return PlacementSlope(np.nan, np.nan, 0, (np.nan, np.nan))
    speed = states[:, HIP_SPEED_INDEX]
    end = greedy_end_positions(values, actions, states)
    span = (float(speed.min()), float(speed.max()))
    if span[1] - span[0] <= 0.0:
        return PlacementSlope(np.nan, float(end.mean()), len(end), span)
    if np.all(end == end[0]):  # a constant: exactly 0, not the round-off of the fit
        return PlacementSlope(0.0, float(end[0]), len(end), span)
    centred = speed - speed.mean()
    slope = float(centred @ (end - end.mean()) / (centred @ centred))
    return PlacementSlope(slope, float(end.mean() - slope * speed.mean()), len(end), span)
