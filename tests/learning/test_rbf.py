"""The Gaussian RBF network: separable features against a dense twin, NLMS steps, cutoff."""

from __future__ import annotations

import numpy as np
import pytest

from biped.learning.rbf import GaussianRBF, grbf_features, grbf_update, grbf_values
from tests.learning.twins import grbf_dense_twin, grbf_update_twin

LOWER = np.array([-1.0, 0.0, 2.0])
UPPER = np.array([1.0, 0.5, 3.0])
N_CENTRES = np.array([5, 4, 1])


def dense_features(rbf: GaussianRBF, state) -> np.ndarray:
    index, phi = rbf.features(state)
    dense = np.zeros(rbf.weights.shape[0])
    np.add.at(dense, index, phi)
    assert len(np.unique(index)) == len(index)
    return dense


@pytest.mark.parametrize("normalised", [True, False])
@pytest.mark.parametrize("cutoff_widths", [None, 1.5])
def test_features_agree_with_the_dense_twin(normalised, cutoff_widths):
    widths = np.array([0.3, 0.2, 0.7])
    rbf = GaussianRBF(LOWER, UPPER, 3, N_CENTRES, widths, normalised, cutoff_widths)
    rng = np.random.default_rng(0)
    extent = UPPER - LOWER
    for state in rng.uniform(LOWER - 0.3 * extent, UPPER + 0.3 * extent, size=(200, 3)):
        expected = grbf_dense_twin(
            state,
            LOWER,
            UPPER,
            N_CENTRES,
            widths,
            normalised,
            np.inf if cutoff_widths is None else cutoff_widths,
        )
        np.testing.assert_allclose(dense_features(rbf, state), expected, rtol=1e-12, atol=1e-300)


def test_centres_lie_on_the_grid_and_the_default_width_is_the_spacing():
    rbf = GaussianRBF(LOWER, UPPER, 1, N_CENTRES)
    np.testing.assert_allclose(rbf.spacing, [0.5, 0.5 / 3, 0.0])
    np.testing.assert_allclose(rbf.widths, [0.5, 0.5 / 3, 1.0])
    assert rbf.centres.shape == (20, 3)
    np.testing.assert_allclose(rbf.centres[0], [-1.0, 0.0, 2.5])
    np.testing.assert_allclose(rbf.centres[-1], [1.0, 0.5, 2.5])
    # At a centre, that centre's feature is the largest.
    index, phi = rbf.features(rbf.centres[7])
    assert index[np.argmax(phi)] == 7


def test_normalised_features_are_a_partition_of_unity_and_represent_a_constant():
    rbf = GaussianRBF(LOWER, UPPER, 2, N_CENTRES, initial_value=-0.4)
    rng = np.random.default_rng(1)
    for state in rng.uniform(LOWER, UPPER, size=(50, 3)):
        assert rbf.features(state)[1].sum() == pytest.approx(1.0, rel=1e-13)
        np.testing.assert_allclose(rbf.values(state), [-0.4, -0.4], rtol=1e-13)


def test_unnormalised_reset_is_exact_at_the_centre_of_the_box():
    rbf = GaussianRBF(LOWER, UPPER, 2, N_CENTRES, normalised=False, initial_value=-1.0)
    np.testing.assert_allclose(rbf.values(0.5 * (LOWER + UPPER)), [-1.0, -1.0], rtol=1e-13)
    assert rbf.values(LOWER)[0] > -1.0  # the sum of the Gaussians falls off toward a corner


@pytest.mark.parametrize("normalised", [True, False])
def test_value_and_update_kernels_agree_with_their_twins(normalised):
    rbf = GaussianRBF(LOWER, UPPER, 3, N_CENTRES, normalised=normalised, cutoff_widths=2.0)
    rng = np.random.default_rng(2)
    weights = rng.normal(size=rbf.weights.shape)
    for state in rng.uniform(LOWER, UPPER, size=(30, 3)):
        phi = dense_features(rbf, state)
        count, squares = grbf_features(state, *rbf._arguments)
        assert count == np.count_nonzero(phi)
        out = np.empty(3)
        assert grbf_values(state, *rbf._arguments, weights, out)
        np.testing.assert_allclose(out, phi @ weights, rtol=1e-12)
        assert squares == pytest.approx(phi @ phi, rel=1e-12)
        expected, expected_error = grbf_update_twin(weights, phi, 2, 0.5, 0.3)
        error = grbf_update(state, *rbf._arguments, weights, 2, 0.5, 0.3)
        np.testing.assert_allclose(weights, expected, rtol=1e-12, atol=1e-15)
        assert error == pytest.approx(expected_error, rel=1e-12)


@pytest.mark.parametrize("normalised", [True, False])
def test_an_update_moves_the_estimate_by_alpha_of_the_error(normalised):
    rbf = GaussianRBF(LOWER, UPPER, 2, N_CENTRES, normalised=normalised)
    state = np.array([0.2, 0.1, 2.2])
    before = rbf.values(state)
    error = rbf.update(state, 1, target=2.0, step_size=0.25)
    assert error == pytest.approx(2.0 - before[1])
    after = rbf.values(state)
    assert after[1] == pytest.approx(before[1] + 0.25 * error, rel=1e-12)
    assert after[0] == before[0]


def test_the_cutoff_skips_far_centres_at_small_cost():
    exact = GaussianRBF(LOWER, UPPER, 1, [9, 9, 9])
    cut = GaussianRBF(LOWER, UPPER, 1, [9, 9, 9], cutoff_widths=3.0)
    rng = np.random.default_rng(3)
    worst = 0.0
    for state in rng.uniform(LOWER, UPPER, size=(50, 3)):
        index, phi = cut.features(state)
        assert len(index) <= 7**3 < 9**3
        worst = max(worst, np.abs(dense_features(cut, state) - dense_features(exact, state)).max())
    assert 0.0 < worst < 0.02


@pytest.mark.parametrize(
    ("options", "field"),
    [
        ({"n_centres": 0}, "n_centres"),
        ({"widths": 0.0}, "widths"),
        ({"widths": 0.001}, "widths"),
        ({"widths": [0.1, 0.1]}, "widths"),
        ({"normalised": "yes"}, "normalised"),
        ({"cutoff_widths": -1.0}, "cutoff_widths"),
        ({"cutoff_widths": np.inf}, "cutoff_widths"),
    ],
)
def test_bad_parameters_raise_value_error_naming_the_field(options, field):
    with pytest.raises(ValueError, match=field):
        GaussianRBF(LOWER, UPPER, 2, **{"n_centres": N_CENTRES, **options})
