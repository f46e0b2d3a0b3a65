"""The slope of the greedy end position against the hip speed, on agents of known slope."""

import numpy as np
import pytest

from biped.experiments.state_use import greedy_end_positions, placement_slope
from biped.learning import QLearner, make_approximator
from biped.tasks.actions import make_action_set

ACTIONS = make_action_set("end-position", (-0.05, 0.35, 0.04), (0.35, 0.35, 0.1), 0.12, 0.35)
ENDS = np.array(ACTIONS.end_positions_m)


def raibert_like(slope_s: float, offset_m: float):
    """Q peaks at the action nearest ``offset + slope * v``: a known greedy end position."""

    def values(state):
        wanted = offset_m + slope_s * state[0]
        return -np.abs(ENDS - wanted)

    return values


def test_a_synthetic_agent_of_known_slope_is_measured_exactly():
    speeds = np.linspace(0.2, 1.0, 41)
    states = np.stack([speeds, np.zeros(41), np.full(41, 0.3)], axis=1)
    # Every wanted end position lies on the action grid: the greedy one is exactly it.
    agent = raibert_like(0.2, 0.03)
    np.testing.assert_allclose(greedy_end_positions(agent, ACTIONS, states[::10]),
                               [0.07, 0.11, 0.15, 0.19, 0.23])  # fmt: skip
    fit = placement_slope(agent, ACTIONS, states[::10])
    assert fit.slope_s == pytest.approx(0.2, abs=1e-12)
    assert fit.intercept_m == pytest.approx(0.03, abs=1e-12)
    assert fit.n_states == 5 and fit.speed_range_mps == (0.2, 1.0)
    # Between grid points the greedy end is rounded to the grid; the slope stays near 0.2.
    assert placement_slope(agent, ACTIONS, states).slope_s == pytest.approx(0.2, abs=0.01)
    assert placement_slope(raibert_like(-0.1, 0.25), ACTIONS, states).slope_s < -0.09


def test_a_constant_or_an_untrained_agent_has_slope_0():
    states = np.stack([np.linspace(0.2, 1.0, 9), np.zeros(9), np.zeros(9)], axis=1)
    untrained = QLearner(make_approximator("cmac", [-0.1] * 3, [1.3, 0.4, 0.7], 11))
    fit = placement_slope(untrained.values, ACTIONS, states)
    assert fit.slope_s == 0.0 and fit.intercept_m == pytest.approx(ENDS.mean())
    ends = greedy_end_positions(untrained.values, ACTIONS, states)
    np.testing.assert_allclose(ends, ENDS.mean())  # every action tied: their mean


def test_too_few_speeds_give_no_slope():
    assert np.isnan(placement_slope(raibert_like(0.2, 0.0), ACTIONS, np.zeros((0, 3))).slope_s)
    same = np.array([[0.5, 0.0, 0.2], [0.5, 0.1, 0.3]])
    assert np.isnan(placement_slope(raibert_like(0.2, 0.0), ACTIONS, same).slope_s)


def test_the_greedy_map_bins_a_known_agent_by_speed_and_slope():
    from biped.experiments.state_use import greedy_by_speed_and_slope

    # Wanted end 0.03 + 0.2 v + 1.2 slope: on the grid at these states.
    def agent(state):
        return -np.abs(ENDS - (0.03 + 0.2 * state[0] + 1.2 * state[-1]))

    states = np.array([[0.2, 0.0, 0.3, -0.1], [0.6, 0.0, 0.3, 0.0], [1.0, 0.0, 0.3, 0.1],
                       [1.0, 0.0, 0.3, 0.0], [0.6, 0.0, 0.3, 0.0]])  # fmt: skip
    means, counts = greedy_by_speed_and_slope(agent, ACTIONS, states, (0.0, 0.5, 1.5))
    np.testing.assert_array_equal(counts, [[1, 0], [0, 3], [0, 1]])
    assert means[0, 0] == pytest.approx(0.03 + 0.04 - 0.12)
    assert means[1, 1] == pytest.approx((0.15 + 0.15 + 0.23) / 3)
    assert means[2, 1] == pytest.approx(0.35) and np.isnan(means[0, 1])
    with pytest.raises(ValueError, match="speed_edges_mps"):
        greedy_by_speed_and_slope(agent, ACTIONS, states, (1.0, 0.5))
