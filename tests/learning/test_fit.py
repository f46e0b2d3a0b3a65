"""Function approximation proper: fitting a smooth 2-D function from seeded random samples."""

from __future__ import annotations

import numpy as np
import pytest

from biped.learning import make_approximator

LOWER = np.array([-np.pi, -np.pi])
UPPER = np.array([np.pi, np.pi])


def smooth(states: np.ndarray) -> np.ndarray:
    return np.sin(states[..., 0]) * np.cos(states[..., 1])


def rms_after_training(kind: str, n_samples: int = 20000, **options) -> float:
    approximator = make_approximator(kind, LOWER, UPPER, 1, **options)
    rng = np.random.default_rng(0)
    samples = rng.uniform(LOWER, UPPER, size=(n_samples, 2))
    for state, target in zip(samples, smooth(samples), strict=True):
        approximator.update(state, 0, float(target), 0.2)
    axis = np.linspace(-np.pi, np.pi, 41)
    grid = np.stack(np.meshgrid(axis, axis, indexing="ij"), axis=-1).reshape(-1, 2)
    predicted = np.array([approximator.values(state)[0] for state in grid])
    return float(np.sqrt(np.mean((predicted - smooth(grid)) ** 2)))


# The function's own RMS over the box is 0.5; the thresholds are a few percent of that.
@pytest.mark.parametrize(
    ("kind", "options", "threshold"),
    [
        ("cmac", {"n_tilings": 16, "tile_width": (UPPER - LOWER) / 6}, 0.035),
        ("cmac", {"n_tilings": 16, "tile_width": (UPPER - LOWER) / 6, "hash_size": 4093}, 0.04),
        ("grbf", {"n_centres": 11}, 0.02),
        ("grbf", {"n_centres": 11, "normalised": False}, 0.03),
    ],
)
def test_cmac_and_grbf_fit_a_smooth_function(kind, options, threshold):
    assert rms_after_training(kind, **options) < threshold


def test_generalisation_beats_a_table_of_finer_cells_on_the_same_samples():
    cmac = rms_after_training("cmac", n_tilings=16, tile_width=(UPPER - LOWER) / 6)
    table = rms_after_training("table", n_cells=20)
    assert cmac < 0.5 * table
