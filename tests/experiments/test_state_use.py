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


def test_the_partial_slope_of_raiberts_rule_is_its_gain_at_a_fixed_command():
    """Raibert's rule as an agent, end = (T_st / 2 + k) v - k v_d, over states whose speed
    follows the command: the partial slope is T_st / 2 + k, the command's -k; the pooled slope
    mixes the commands in and is far lower."""
    from biped.control.placement import RaibertPlacement
    from biped.experiments.state_use import partial_placement_slope

    rule = RaibertPlacement()
    k, rise = rule.gain_s, rule.stance_time_s / 2.0 + rule.gain_s
    assert rise == pytest.approx(0.4)

    def agent(state):
        return -np.abs(ENDS - (rise * state[0] - k * state[3]))

    # At each command, speeds whose wanted end is on the action grid (greedy = it, exactly):
    # v = (end + k v_d) / rise, higher at higher commands, as a learner's visits are.
    rows = []
    for command, grid_ends in ((0.3, ENDS[1:5]), (0.6, ENDS[2:7]), (0.9, ENDS[3:9])):
        rows += [[(e + k * command) / rise, 0.0, 0.3, command] for e in grid_ends]
    states = np.array(rows)
    fit = partial_placement_slope(agent, ACTIONS, states)
    assert fit.slope_s == pytest.approx(rise, abs=1e-12)
    assert fit.command_slope_s == pytest.approx(-k, abs=1e-12)
    assert fit.intercept_m == pytest.approx(0.0, abs=1e-12)
    assert (fit.n_states, fit.n_commands, fit.command_range_mps) == (15, 3, (0.3, 0.9))
    # The same plane from numpy's least squares, independently.
    design = np.stack([np.ones(len(states)), states[:, 0], states[:, 3]], axis=1)
    ends = greedy_end_positions(agent, ACTIONS, states)
    np.testing.assert_allclose(
        np.linalg.lstsq(design, ends, rcond=None)[0], [0.0, rise, -k], atol=1e-12
    )
    pooled = placement_slope(agent, ACTIONS, states).slope_s
    assert pooled == pytest.approx(np.polyfit(states[:, 0], ends, 1)[0], abs=1e-12)
    assert pooled < rise - 0.1  # the commands pull it down
    # A residual agent of the base "raibert" that never corrects walks the project's own rule
    # (clipped to the reach -0.05..0.35 m, which these states stay inside): the same slopes.
    residual = make_action_set(
        "end-position", (-0.05, 0.35, 0.04), (0.35, 0.35, 0.1), 0.12, 0.35, base="raibert",
        correction_range_m=(-0.1, 0.1, 0.05),
    )
    zero = residual.end_positions_m.index(0.0)

    def correct_nothing(state):
        q = np.full(residual.n_actions, -1.0)
        q[zero] = 0.0
        return q

    total = partial_placement_slope(correct_nothing, residual, states)
    assert total.slope_s == pytest.approx(rise, abs=1e-12)
    assert total.command_slope_s == pytest.approx(-k, abs=1e-12)
    alone = partial_placement_slope(correct_nothing, residual, states, correction_only=True)
    assert alone.slope_s == 0.0


def test_the_partial_slope_of_a_constant_is_0_and_degenerate_states_give_none():
    from biped.experiments.state_use import partial_placement_slope

    states = np.array([[0.2, 0, 0.3, 0.3], [0.5, 0, 0.3, 0.3], [0.7, 0, 0.3, 0.9],
                       [1.0, 0, 0.3, 0.9]])  # fmt: skip
    untrained = QLearner(make_approximator("cmac", [-0.1] * 4, [1.3, 0.4, 0.7, 1.0], 11))
    fit = partial_placement_slope(untrained.values, ACTIONS, states)
    assert fit.slope_s == 0.0 and fit.command_slope_s == 0.0
    assert fit.intercept_m == pytest.approx(ENDS.mean())
    # One command: the command's slope cannot be fitted; at that command, the pooled slope.
    agent = raibert_like(0.2, 0.03)
    one = states.copy()
    one[:, 3] = 0.6
    fit = partial_placement_slope(agent, ACTIONS, one)
    assert fit.n_commands == 1 and np.isnan(fit.command_slope_s)
    assert fit.slope_s == pytest.approx(placement_slope(agent, ACTIONS, one).slope_s, abs=1e-15)
    # Fewer states than a, b and c; speeds that are a linear function of the commands; one
    # speed; no states: nothing to fit.
    assert np.isnan(partial_placement_slope(agent, ACTIONS, states[1:3]).slope_s)
    collinear = np.array([[0.2, 0, 0.3, 0.3], [0.5, 0, 0.3, 0.6], [0.8, 0, 0.3, 0.9]])
    assert np.isnan(partial_placement_slope(agent, ACTIONS, collinear).slope_s)
    same_speed = np.array([[0.5, 0, 0.3, 0.3], [0.5, 0, 0.3, 0.6], [0.5, 0, 0.3, 0.9]])
    assert np.isnan(partial_placement_slope(agent, ACTIONS, same_speed).slope_s)
    none = partial_placement_slope(agent, ACTIONS, np.zeros((0, 4)))
    assert none.n_states == 0 and np.isnan(none.slope_s)
    # No command to fit against: a clear error.
    with pytest.raises(ValueError, match="no command"):
        partial_placement_slope(agent, ACTIONS, states[:, :3])
    with pytest.raises(ValueError, match="command_mps"):
        partial_placement_slope(agent, ACTIONS, states[:, :3], command_mps=[0.3, 0.6])


def test_the_value_map_draws_the_slope_at_a_fixed_command(tmp_path):
    """The third panel's dashed line of the partial fit (tab:green) is drawn when given."""
    from PIL import Image

    from biped.viz.value_map import plot_value_map

    agent = raibert_like(0.2, 0.03)
    speeds = np.linspace(0.2, 1.0, 9)
    visited = (speeds, 0.03 + 0.2 * speeds, 0.2, 0.03)
    box = ([-0.1, -0.1, -0.1, 0.3], [1.3, 0.4, 0.7, 0.9])
    names = ["v", "d", "s", "v_d"]

    def greens(**partial):
        path = plot_value_map(agent, *box, names, ENDS, tmp_path / "map.png", visited=visited,
                              **partial)  # fmt: skip
        with Image.open(path) as image:
            rgb = np.asarray(image.convert("RGB")).astype(int)
        return int(np.sum(np.abs(rgb - [0x2C, 0xA0, 0x2C]).sum(axis=2) < 30))

    assert greens() == 0
    assert greens(partial=(0.4, -0.3, 0.0, 0.6)) > 100
