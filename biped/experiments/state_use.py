"""Does a learned agent use its state? The greedy end position against the hip speed.

A foot-placement agent that has learned something about walking puts the foot further ahead
the faster the hip moves (Raibert's rule and the capture point both do). An agent that learned a
constant, or a tie of a few actions everywhere, does not. :func:`placement_slope` measures it:
over the touchdown states an agent visited, the least-squares slope of its greedy end position
against the hip speed ``v_hip_x+`` (state component 0), in metres of end position per m/s of
speed, that is seconds. A positive slope is the physically sensible direction.

With a speed command in the state (``TWRLConfig.speed_command_mps``) that pooled slope mixes
two things: the hip speed follows the command across trials, and a sensible placement falls
with the command at a given speed (Raibert's rule ``(T_st / 2 + k) v - k v_d``). Its pooled
slope is ``T_st / 2 + k`` less ``k`` times the regression of the command on the speed, and can
be negative. :func:`partial_placement_slope` fits ``end = a + b v + c v_d`` instead: ``b`` is
d(end)/d(v) at a fixed command, what rises for Raibert's rule (``b = T_st / 2 + k = 0.4 s``)
whatever the commands the speeds came with.

The greedy end position at a state is the mean of the end positions of the actions tied for the
best value there (within :data:`TIE_TOLERANCE`): the expected end position under the uniform
tie-break that learning uses, and a deterministic number.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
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
    values: Callable[[np.ndarray], np.ndarray],
    actions: ActionSet,
    states: ArrayLike,
    desired_speed_mps: float | ArrayLike | None = None,
    correction_only: bool = False,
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
    desired_speed_mps
        With a residual action set (a base, :attr:`ActionSet.residual`): the desired speed
        of the base's rule, one for all states or one per state (m/s).
    correction_only
        With a residual action set: the greedy correction alone (with the base
        "raibert-capped", the greedy cap), not the end position (the base's plus the
        correction, clipped to the reach).
    """
    states = np.asarray(states, dtype=np.float64)
    n = actions.n_actions
    ends = np.array([actions.value_m(a) for a in range(n)])
    total = actions.residual and not correction_only
    if total:
        if desired_speed_mps is None:
            raise ValueError(
                "greedy_end_positions: a residual action set's end position needs "
                "desired_speed_mps"
            )
        desired = np.broadcast_to(np.asarray(desired_speed_mps, dtype=np.float64), len(states))
    out = np.empty(len(states))
    for i, state in enumerate(states):
        q = np.asarray(values(state))
        tied = q >= q.max() - TIE_TOLERANCE
        if total:
            v, vd = float(state[HIP_SPEED_INDEX]), float(desired[i])
            out[i] = np.mean([actions.end_m(a, v, vd) for a in range(n) if tied[a]])
        else:
            out[i] = ends[tied].mean()
    return out


def placement_slope(
    values: Callable[[np.ndarray], np.ndarray],
    actions: ActionSet,
    states: ArrayLike,
    desired_speed_mps: float | ArrayLike | None = None,
    correction_only: bool = False,
) -> PlacementSlope:
    """Fit the greedy end position against the hip speed over ``states`` (shape (n, dim));
    ``desired_speed_mps`` and ``correction_only`` as in :func:`greedy_end_positions` (a
    residual action set's: its end position, the base's term included, or the correction)."""
    states = np.asarray(states, dtype=np.float64)
    if states.ndim != 2:
        raise ValueError(f"states must have shape (n, dim), got {states.shape}")
    if states.shape[0] == 0:
        return PlacementSlope(np.nan, np.nan, 0, (np.nan, np.nan))
    speed = states[:, HIP_SPEED_INDEX]
    end = greedy_end_positions(values, actions, states, desired_speed_mps, correction_only)
    span = (float(speed.min()), float(speed.max()))
    if span[1] - span[0] <= 0.0:
        return PlacementSlope(np.nan, float(end.mean()), len(end), span)
    if np.all(end == end[0]):  # a constant: exactly 0, not the round-off of the fit
        return PlacementSlope(0.0, float(end[0]), len(end), span)
    centred = speed - speed.mean()
    slope = float(centred @ (end - end.mean()) / (centred @ centred))
    return PlacementSlope(slope, float(end.mean() - slope * speed.mean()), len(end), span)


#: The state component that is the commanded speed, with speed commands (m/s).
COMMAND_INDEX = 3

#: Speeds and commands whose centred cross-product matrix has a determinant below this fraction
#: of the product of its diagonal are collinear: the fit cannot tell the speed from the command.
COLLINEAR_RTOL = 1e-12


@dataclass(frozen=True)
class PartialSlope:
    """The fitted plane ``end = intercept + slope * v_hip + command_slope * v_d``.

    Attributes
    ----------
    slope_s : float
        d(greedy end position) / d(hip speed) at a fixed command, m per m/s = s. With one
        command value among the states it is the pooled slope (the fit at that command); NaN
        with fewer states than the fit's parameters, fewer than two distinct speeds, or speeds
        that are an exact linear function of the commands.
    command_slope_s : float
        d(greedy end position) / d(command) at a fixed hip speed (s); NaN with one command
        value (nothing to fit it from) and wherever ``slope_s`` is NaN.
    intercept_m : float
        The fitted end position at zero speed and zero command (m); with one command value,
        at zero speed.
    n_states : int
        States fitted.
    n_commands : int
        Distinct command values among them.
    speed_range_mps, command_range_mps : tuple of float
        The lowest and highest hip speed and command among them (m/s).
    """

    slope_s: float
    command_slope_s: float
    intercept_m: float
    n_states: int
    n_commands: int
    speed_range_mps: tuple[float, float]
    command_range_mps: tuple[float, float]


def partial_placement_slope(
    values: Callable[[np.ndarray], np.ndarray],
    actions: ActionSet,
    states: ArrayLike,
    command_mps: ArrayLike | None = None,
    correction_only: bool = False,
) -> PartialSlope:
    """Fit the greedy end position against the hip speed and the command over ``states``.

    The least-squares plane ``end = a + b v + c v_d`` (:class:`PartialSlope`); ``b`` is the
    partial slope, the end position's rise with the hip speed at a fixed command.

    Parameters
    ----------
    values, actions
        As in :func:`greedy_end_positions`.
    states
        Shape (n, dim).
    command_mps
        The commanded speed at each state, shape (n,) (m/s); by default the states' component
        :data:`COMMAND_INDEX` (a speed-command agent's). A residual action set's base is
        evaluated at this command (its desired speed).
    correction_only
        As in :func:`greedy_end_positions`.

    Returns
    -------
    PartialSlope
        Degenerate inputs give NaN where nothing can be fitted (see its attributes), never an
        arbitrary number.

    Raises
    ------
    ValueError
        If ``states`` is not 2-D, has no command component and no ``command_mps`` is given,
        or ``command_mps`` does not have one finite value per state.
    """
    states = np.asarray(states, dtype=np.float64)
    if states.ndim != 2:
        raise ValueError(f"states must have shape (n, dim), got {states.shape}")
    if command_mps is None:
        if states.shape[1] <= COMMAND_INDEX:
            raise ValueError(
                f"partial_placement_slope: states of dim {states.shape[1]} have no command "
                f"(component {COMMAND_INDEX}); pass command_mps"
            )
        command = states[:, COMMAND_INDEX].copy()
    else:
        command = np.asarray(command_mps, dtype=np.float64)
        if command.shape != (states.shape[0],) or not np.all(np.isfinite(command)):
            raise ValueError(
                f"command_mps must hold one finite command per state ({states.shape[0]}), got "
                f"shape {command.shape}"
            )
    n = states.shape[0]
    nan2 = (np.nan, np.nan)
    if n == 0:
        return PartialSlope(np.nan, np.nan, np.nan, 0, 0, nan2, nan2)
    speed = states[:, HIP_SPEED_INDEX]
    end = greedy_end_positions(values, actions, states, command, correction_only)
    span = (float(speed.min()), float(speed.max()))
    command_span = (float(command.min()), float(command.max()))
    n_commands = int(np.unique(command).size)

    def result(b: float, c: float, a: float) -> PartialSlope:
        return PartialSlope(b, c, a, n, n_commands, span, command_span)

    if span[1] - span[0] <= 0.0:
        return result(np.nan, np.nan, float(end.mean()))
    if n_commands == 1:
        # One command: the plane is the line at that command; b is the pooled slope.
        if np.all(end == end[0]):
            return result(0.0, np.nan, float(end[0]))
        dv = speed - speed.mean()
        b = float(dv @ (end - end.mean()) / (dv @ dv))
        return result(b, np.nan, float(end.mean() - b * speed.mean()))
    if n < 3:  # a, b and c from fewer than three states
        return result(np.nan, np.nan, np.nan)
    dv, dc, de = speed - speed.mean(), command - command.mean(), end - end.mean()
    svv, scc, svc = float(dv @ dv), float(dc @ dc), float(dv @ dc)
    det = svv * scc - svc * svc
    if det <= COLLINEAR_RTOL * svv * scc:
        return result(np.nan, np.nan, np.nan)
    if np.all(end == end[0]):  # a constant: exactly 0, not the round-off of the fit
        return result(0.0, 0.0, float(end[0]))
    sve, sce = float(dv @ de), float(dc @ de)
    b = (scc * sve - svc * sce) / det
    c = (svv * sce - svc * sve) / det
    return result(b, c, float(end.mean() - b * speed.mean() - c * command.mean()))


#: The ground-slope bands of :func:`greedy_by_speed_and_slope` (rad, positive uphill): down,
#: level, up.
SLOPE_BANDS_RAD = ((-np.inf, -0.03), (-0.03, 0.03), (0.03, np.inf))


def greedy_by_speed_and_slope(
    values: Callable[[np.ndarray], np.ndarray],
    actions: ActionSet,
    states: ArrayLike,
    speed_edges_mps: Sequence[float],
    slope_bands_rad: Sequence[tuple[float, float]] = SLOPE_BANDS_RAD,
    desired_speed_mps: float | ArrayLike | None = None,
    correction_only: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """The mean greedy end position (m) over ``states`` in each (slope band, speed band)
    (``desired_speed_mps``, ``correction_only``: :func:`greedy_end_positions`'s).

    The ground slope is the states' last component (an agent of the terrain knowledge
    ``"local-slope"``); a band ``[low, high)`` of each; speed band ``j`` is
    ``[speed_edges_mps[j], speed_edges_mps[j + 1])``.

    Returns
    -------
    means, counts : ndarray
        Shape (len(slope_bands_rad), len(speed_edges_mps) - 1); a mean is NaN where no state
        falls in its cell.
    """
    states = np.asarray(states, dtype=np.float64)
    if states.ndim != 2 or states.shape[1] < 2:
        raise ValueError(f"states must have shape (n, dim >= 2), got {states.shape}")
    edges = np.asarray(speed_edges_mps, dtype=np.float64)
    if edges.ndim != 1 or edges.size < 2 or np.any(np.diff(edges) <= 0.0):
        raise ValueError(f"speed_edges_mps must be at least 2 increasing numbers, got {edges}")
    ends = greedy_end_positions(values, actions, states, desired_speed_mps, correction_only)
    speed, slope = states[:, HIP_SPEED_INDEX], states[:, -1]
    means = np.full((len(slope_bands_rad), edges.size - 1), np.nan)
    counts = np.zeros(means.shape, dtype=np.int64)
    for i, (low, high) in enumerate(slope_bands_rad):
        for j in range(edges.size - 1):
            cell = (slope >= low) & (slope < high) & (speed >= edges[j]) & (speed < edges[j + 1])
            counts[i, j] = int(cell.sum())
            if counts[i, j]:
                means[i, j] = float(ends[cell].mean())
    return means, counts


def run_greedy_map(
    run_dir: str, speed_edges_mps: Sequence[float] = (0.2, 0.5, 0.8, 1.1, 1.4)
) -> dict:
    """:func:`greedy_by_speed_and_slope` of a run's final agent over the touchdown states the
    run visited (its ``checkpoint.npz`` and ``config.json``), as a dict."""
    from pathlib import Path

    from biped.experiments.checkpoint import load_checkpoint
    from biped.experiments.files import read_json
    from biped.tasks.twrl import action_set
    from biped.tasks.twrl_config import TWRLConfig

    config = TWRLConfig.from_dict(read_json(Path(run_dir) / "config.json")["config"])
    progress = load_checkpoint(Path(run_dir) / "checkpoint.npz").progress
    states = np.asarray(progress.visited_states())
    actions = action_set(config)
    desired = desired_speeds(config, states)
    means, counts = greedy_by_speed_and_slope(
        progress.learner.values, actions, states, speed_edges_mps, desired_speed_mps=desired
    )
    out = {
        "speed_edges_mps": list(speed_edges_mps),
        "slope_bands_rad": [list(b) for b in SLOPE_BANDS_RAD],
        "greedy_end_m": means.tolist(),
        "touchdowns": counts.tolist(),
    }
    if actions.residual:
        corrections, _ = greedy_by_speed_and_slope(
            progress.learner.values, actions, states, speed_edges_mps, correction_only=True
        )
        out["greedy_correction_m"] = corrections.tolist()
    return out


def desired_speeds(config, states: ArrayLike) -> np.ndarray | float:
    """The desired speed at each of ``states`` of a run of ``config`` (m/s): the commanded
    speed, the state's fourth component, with speed commands; else the config's one."""
    states = np.asarray(states, dtype=np.float64)
    if config.speed_command_mps and states.ndim == 2 and states.shape[0]:
        return states[:, 3]
    return float(config.desired_speed_mps)


def main(argv: list[str] | None = None) -> int:
    """``python -m biped.experiments.state_use RUN_DIR ...``: each run's greedy map as JSON."""
    import json
    import sys

    runs = sys.argv[1:] if argv is None else argv
    if not runs:
        print("usage: python -m biped.experiments.state_use RUN_DIR ...", file=sys.stderr)
        return 2
    for run in runs:
        print(json.dumps({"run": run, **run_greedy_map(run)}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
