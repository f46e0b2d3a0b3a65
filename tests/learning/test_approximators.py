"""What every approximator promises through the interface, and the factory that names them."""

from __future__ import annotations

import numpy as np
import pytest

from biped.learning import (
    APPROXIMATORS,
    CMAC,
    Approximator,
    GaussianRBF,
    TableApproximator,
    approximator_from_state_dict,
    make_approximator,
)

LOWER = np.array([-0.5, -0.3, 0.0])
UPPER = np.array([1.5, 0.3, 0.6])
KINDS = {
    "table": {"n_cells": 6},
    "cmac": {"n_tilings": 8},
    "cmac-hashed": {"n_tilings": 8, "hash_size": 5003, "hash_seed": 2},
    "grbf": {"n_centres": 5},
    "grbf-unnormalised": {"n_centres": 5, "normalised": False, "cutoff_widths": 3.0},
}


@pytest.fixture(params=list(KINDS))
def approximator(request) -> Approximator:
    kind = request.param.split("-")[0]
    return make_approximator(kind, LOWER, UPPER, 5, **KINDS[request.param])


def trained(approximator: Approximator, seed: int = 0) -> Approximator:
    rng = np.random.default_rng(seed)
    for state in rng.uniform(LOWER, UPPER, size=(300, 3)):
        approximator.update(state, int(rng.integers(5)), float(rng.normal()), 0.2)
    return approximator


def test_the_factory_builds_each_kind():
    assert set(APPROXIMATORS) == {"table", "cmac", "grbf"}
    assert isinstance(make_approximator("table", LOWER, UPPER, 2), TableApproximator)
    assert isinstance(make_approximator("cmac", LOWER, UPPER, 2), CMAC)
    assert isinstance(make_approximator("grbf", LOWER, UPPER, 2), GaussianRBF)


def test_an_unknown_kind_raises_naming_the_known_ones():
    with pytest.raises(ValueError, match="'table', 'cmac', 'grbf'.*'tiles'"):
        make_approximator("tiles", LOWER, UPPER, 2)


def test_an_option_of_another_kind_raises_value_error():
    with pytest.raises(ValueError, match="n_tilings"):
        make_approximator("table", LOWER, UPPER, 2, n_tilings=8)


def test_values_have_one_entry_per_action_and_are_a_copy(approximator):
    state = np.array([0.2, 0.0, 0.3])
    q = approximator.values(state)
    assert q.shape == (5,) and q.dtype == np.float64
    q[:] = 99.0
    assert np.all(approximator.values(state) == 0.0)
    assert approximator.values(list(state)).shape == (5,)
    with pytest.raises(ValueError):
        approximator.weights[0, 0] = 1.0  # read-only view


def test_an_update_moves_the_estimate_by_alpha_of_the_error(approximator):
    trained(approximator)
    state = np.array([0.7, 0.1, 0.2])
    if isinstance(approximator, CMAC):
        assert len(set(approximator.active_tiles(state))) == 8  # no collision within the state
    before = approximator.values(state)
    error = approximator.update(state, 3, target=-1.0, step_size=0.4)
    assert error == pytest.approx(-1.0 - before[3], rel=1e-12)
    after = approximator.values(state)
    assert after[3] == pytest.approx(before[3] + 0.4 * error, rel=1e-10, abs=1e-12)
    np.testing.assert_array_equal(np.delete(after, 3), np.delete(before, 3))
    assert approximator.value(state, 3) == after[3]
    assert approximator.max_value(state) == after.max()


def test_reset_sets_every_value(approximator):
    trained(approximator)
    approximator.reset(-0.25)
    rng = np.random.default_rng(1)
    for state in rng.uniform(LOWER, UPPER, size=(20, 3)):
        if isinstance(approximator, GaussianRBF) and not approximator.normalised:
            continue  # a constant is not representable; tested in test_rbf
        np.testing.assert_allclose(approximator.values(state), -0.25, rtol=1e-12)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda a: a.values([0.1, 0.2]), "shape"),
        (lambda a: a.values([[0.1, 0.2, 0.3]]), "shape"),
        (lambda a: a.values([0.1, np.nan, 0.3]), "finite"),
        (lambda a: a.update([0.1, 0.0, 0.3], 5, 1.0, 0.1), "action"),
        (lambda a: a.update([0.1, 0.0, 0.3], -1, 1.0, 0.1), "action"),
        (lambda a: a.update([0.1, 0.0, 0.3], 1.0, 1.0, 0.1), "action"),
        (lambda a: a.update([0.1, 0.0, 0.3], 0, np.nan, 0.1), "target"),
        (lambda a: a.update([0.1, 0.0, 0.3], 0, 1.0, 0.0), "step_size"),
        (lambda a: a.update([0.1, 0.0, 0.3], 0, 1.0, 1.5), "step_size"),
        (lambda a: a.update([0.1, 0.0, np.inf], 0, 1.0, 0.1), "finite"),
    ],
)
def test_bad_input_raises_and_changes_nothing(approximator, call, match):
    trained(approximator)
    before = approximator.weights.copy()
    with pytest.raises(ValueError, match=match):
        call(approximator)
    np.testing.assert_array_equal(approximator.weights, before)


def test_the_state_dict_rebuilds_an_identical_independent_copy(approximator):
    trained(approximator)
    state_dict = approximator.state_dict()
    assert all(np.asarray(v).dtype != object for v in state_dict.values())
    copy = approximator_from_state_dict(state_dict)
    assert type(copy) is type(approximator) and copy.n_parameters == approximator.n_parameters
    rng = np.random.default_rng(2)
    for state in rng.uniform(LOWER - 0.2, UPPER + 0.2, size=(50, 3)):
        np.testing.assert_array_equal(copy.values(state), approximator.values(state))
    copy.update([0.1, 0.1, 0.1], 0, 5.0, 0.5)
    assert not np.array_equal(copy.weights, approximator.weights)
    np.testing.assert_array_equal(approximator.copy().weights, approximator.weights)


def test_a_state_dict_of_an_unknown_kind_is_refused():
    state_dict = make_approximator("table", LOWER, UPPER, 2).state_dict()
    state_dict["kind"] = np.array("lookup")
    with pytest.raises(ValueError, match="kind"):
        approximator_from_state_dict(state_dict)
    state_dict["kind"] = np.array("table")
    state_dict["weights"] = state_dict["weights"][:-1]
    with pytest.raises(ValueError, match="weights"):
        approximator_from_state_dict(state_dict)
