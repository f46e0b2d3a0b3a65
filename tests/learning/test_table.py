"""The table: one cell per state, clipped at the edges, no generalisation between cells."""

from __future__ import annotations

import numpy as np
import pytest

from biped.learning.table import TableApproximator, table_cell, table_update
from tests.learning.twins import table_cell_twin

LOWER = np.array([-0.5, 0.0, 1.0])
UPPER = np.array([1.5, 0.3, 2.0])
N_CELLS = np.array([4, 3, 5])


def test_cell_kernel_agrees_with_its_twin_inside_and_outside_the_box():
    table = TableApproximator(LOWER, UPPER, 2, n_cells=N_CELLS)
    rng = np.random.default_rng(0)
    extent = UPPER - LOWER
    for state in rng.uniform(LOWER - extent, UPPER + extent, size=(500, 3)):
        expected = table_cell_twin(state, LOWER, UPPER, N_CELLS)
        box = np.stack([LOWER, UPPER, N_CELLS / (UPPER - LOWER)])
        assert table_cell(state, box, N_CELLS) == expected
        assert table.cell(state) == expected


def test_update_kernel_agrees_with_its_twin():
    table = TableApproximator(LOWER, UPPER, 3, n_cells=N_CELLS)
    rng = np.random.default_rng(5)
    weights = rng.normal(size=table.weights.shape)
    for state in rng.uniform(LOWER - 0.5, UPPER + 0.5, size=(100, 3)):
        cell = table_cell_twin(state, LOWER, UPPER, N_CELLS)
        expected = weights.copy()
        expected_error = 0.5 - weights[cell, 2]
        expected[cell, 2] += 0.3 * expected_error
        assert table_update(state, table._box, N_CELLS, weights, 2, 0.5, 0.3) == expected_error
        np.testing.assert_array_equal(weights, expected)
    nan_state = np.array([np.nan, 0.0, 1.5])
    assert np.isnan(table_update(nan_state, table._box, N_CELLS, weights, 0, 1.0, 0.1))


def test_faces_and_outside_states_fall_in_the_edge_cells():
    table = TableApproximator(LOWER, UPPER, 2, n_cells=N_CELLS)
    assert table.cell(LOWER) == 0
    assert table.cell(UPPER) == int(np.prod(N_CELLS)) - 1
    assert table.cell(UPPER + 100.0) == table.cell(UPPER)
    assert table.cell([-1e300, 0.1, 1e300]) == table.cell([-0.5, 0.1, 2.0])
    with pytest.raises(ValueError, match="finite"):
        table.cell([np.nan, 0.1, 1.5])


def test_an_update_changes_only_its_cell_and_action():
    table = TableApproximator(LOWER, UPPER, 3, n_cells=N_CELLS, initial_value=-1.0)
    state = np.array([0.1, 0.15, 1.5])
    assert table.update(state, 1, target=1.0, step_size=0.25) == 2.0
    np.testing.assert_array_equal(table.values(state), [-1.0, -0.5, -1.0])
    assert np.count_nonzero(table.weights != -1.0) == 1
    neighbour = state + np.array([table.cell_width[0], 0.0, 0.0])
    np.testing.assert_array_equal(table.values(neighbour), [-1.0, -1.0, -1.0])


def test_n_parameters_counts_cells_times_actions():
    assert TableApproximator(LOWER, UPPER, 7, n_cells=N_CELLS).n_parameters == 60 * 7
    assert TableApproximator([0.0], [1.0], 2, n_cells=9).n_parameters == 18


@pytest.mark.parametrize(
    ("options", "field"),
    [
        ({"n_cells": 0}, "n_cells"),
        ({"n_cells": [3, 3]}, "n_cells"),
        ({"n_cells": 2.5}, "n_cells"),
        ({"initial_value": np.inf}, "initial_value"),
    ],
)
def test_bad_parameters_raise_value_error_naming_the_field(options, field):
    with pytest.raises(ValueError, match=field):
        TableApproximator(LOWER, UPPER, 2, **options)


@pytest.mark.parametrize(
    ("lower", "upper", "n_actions", "field"),
    [
        ([0.0, 1.0], [1.0, 1.0], 2, "lower"),
        ([0.0, np.nan], [1.0, 2.0], 2, "lower"),
        ([0.0, 0.0], [1.0], 2, "lower"),
        ([0.0], [1.0], 0, "n_actions"),
    ],
)
def test_a_bad_box_or_action_count_raises(lower, upper, n_actions, field):
    with pytest.raises(ValueError, match=field):
        TableApproximator(lower, upper, n_actions)
