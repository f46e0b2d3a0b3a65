"""The greedy-selection kernels against NumPy's reductions, ties included."""

from __future__ import annotations

import numpy as np
import pytest

from biped.learning.greedy import best_and_ties, largest, nearest_best, nth_best
from tests.learning.twins import best_actions_twin, nearest_best_twin


@pytest.mark.parametrize("n", [1, 2, 5, 20])
def test_greedy_kernels_agree_with_their_twin_on_arrays_with_and_without_ties(n):
    rng = np.random.default_rng(n)
    for _ in range(300):
        # Few distinct levels, so that ties (among them ties for the maximum) are common.
        q = rng.integers(-3, 1, size=n).astype(float) * 0.25
        best = best_actions_twin(q)
        first, ties = best_and_ties(q)
        assert (first, ties) == (best[0], len(best))
        assert [nth_best(q, k) for k in range(ties)] == list(best)
        assert largest(q) == np.max(q)


def test_negative_zero_and_large_values_tie_as_numpy_says():
    q = np.array([-0.0, 0.0, -1e300, 0.0])
    assert best_and_ties(q) == (0, 3)
    assert nth_best(q, 2) == 3
    assert largest(np.array([-1e300, -2e300])) == -1e300


@pytest.mark.parametrize("n", [1, 2, 5, 11])
def test_the_deterministic_tie_break_agrees_with_its_twin(n):
    rng = np.random.default_rng(100 + n)
    for _ in range(300):
        q = rng.integers(-3, 1, size=n).astype(float) * 0.25 + rng.normal(0.0, 1e-12, size=n)
        preferred = rng.uniform(-1.0, n)
        for tolerance in (0.0, 1e-9, 0.3):
            assert nearest_best(q, tolerance, preferred) == nearest_best_twin(
                q, tolerance, preferred
            )


def test_the_tie_break_takes_the_near_best_action_nearest_the_preferred_index():
    q = np.array([0.0, 0.0, -1.0, 0.0, -1e-12])
    assert nearest_best(q, 1e-9, 2.0) == 1  # 1 and 3 equally near: the lower index
    assert nearest_best(q, 1e-9, 4.0) == 4  # within the tolerance of the best
    assert nearest_best(q, 0.0, 4.0) == 3  # not with none
    assert nearest_best(np.array([-0.5, -0.2, -0.9]), 1e-9, 0.0) == 1  # no tie: the best
