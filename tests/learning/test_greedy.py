"""The greedy-selection kernels against NumPy's reductions, ties included."""

from __future__ import annotations

import numpy as np
import pytest

from biped.learning.greedy import best_and_ties, largest, nth_best
from tests.learning.twins import best_actions_twin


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
