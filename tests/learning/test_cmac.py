"""CMAC: the tiling geometry of tiles3, hashing, clipping, and the kernels against their twins."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from biped.learning.cmac import CMAC, cmac_tiles, cmac_update, cmac_values, tiling_offsets
from tests.learning.twins import (
    cmac_tiles_twin,
    cmac_update_twin,
    cmac_values_twin,
)

LOWER = np.array([-1.0, 0.0, 2.0])
UPPER = np.array([1.0, 0.5, 3.0])
WIDTH = np.array([0.4, 0.1, 0.3])


def make(**options) -> CMAC:
    options.setdefault("tile_width", WIDTH)
    options.setdefault("n_tilings", 8)
    return CMAC(LOWER, UPPER, 4, **options)


def states(rng: np.random.Generator, n: int, margin: float = 0.0) -> np.ndarray:
    """Uniform states in the box widened by ``margin`` of its extent on each side."""
    extent = UPPER - LOWER
    return rng.uniform(LOWER - margin * extent, UPPER + margin * extent, size=(n, 3))


@pytest.mark.parametrize("n_tilings", [1, 4, 8, 16])
@pytest.mark.parametrize("hash_size", [None, 97])
def test_active_tiles_agree_with_the_numpy_twin(n_tilings, hash_size):
    cmac = make(n_tilings=n_tilings, hash_size=hash_size, hash_seed=3)
    rng = np.random.default_rng(0)
    for state in states(rng, 200, margin=0.3):
        expected = cmac_tiles_twin(
            state, LOWER, UPPER, WIDTH, n_tilings, cmac.hash_size, cmac.hash_table
        )
        np.testing.assert_array_equal(cmac.active_tiles(state), expected)


def test_offsets_are_the_odd_displacements_of_tiles3():
    # Tiling i is displaced by i * (1, 3, 5) / n of a tile, modulo a tile.
    offsets = tiling_offsets(8, 3)
    np.testing.assert_array_equal(offsets[1], [1 / 8, 3 / 8, 5 / 8])
    np.testing.assert_array_equal(offsets[3], [3 / 8, 1 / 8, 7 / 8])
    # With a power-of-two count the odd displacements give each tiling its own offset.
    for k in range(3):
        assert len(set(offsets[:, k])) == 8


def test_each_tiling_activates_exactly_one_tile_that_contains_the_state():
    cmac = make()
    tiles_per_tiling = int(np.prod(cmac.n_tiles))
    rng = np.random.default_rng(1)
    for state in states(rng, 300):
        tiles = cmac.active_tiles(state)
        assert tiles.shape == (8,)
        # Tile i lies in tiling i's block of rows: one tile per tiling.
        np.testing.assert_array_equal(tiles // tiles_per_tiling, np.arange(8))
        for i, tile in enumerate(tiles):
            coords = np.unravel_index(tile % tiles_per_tiling, tuple(cmac.n_tiles))
            low = LOWER + (np.array(coords) - cmac.offsets[i]) * WIDTH
            assert np.all(low <= state) and np.all(state < low + WIDTH)


@pytest.mark.parametrize("k", [0, 1, 2])
def test_a_shift_of_m_eighths_of_a_tile_changes_exactly_m_of_8_tilings(k):
    # The offsets along each dimension are the multiples of 1/8 of a tile, so a shift by m/8
    # of a tile crosses a tile boundary in exactly m tilings (away from the box's faces).
    cmac = make()
    rng = np.random.default_rng(2)
    for _ in range(20):
        state = rng.uniform(LOWER + 0.2 * (UPPER - LOWER), LOWER + 0.4 * (UPPER - LOWER))
        base = cmac.active_tiles(state)
        for m in range(9):
            moved = state.copy()
            moved[k] += m * WIDTH[k] / 8
            assert np.sum(cmac.active_tiles(moved) != base) == m


def test_nearby_states_share_tiles_and_distant_ones_share_none():
    cmac = make()
    rng = np.random.default_rng(3)
    for state in states(rng, 100):
        near = np.clip(state + rng.uniform(-1, 1, 3) * WIDTH / 80, LOWER, UPPER)
        # Each dimension moved by under an eighth of a tile changes at most one tiling.
        assert np.sum(cmac.active_tiles(near) != cmac.active_tiles(state)) <= 3
        far = state.copy()
        k = rng.integers(3)
        far[k] += (
            WIDTH[k] * (1.0 + rng.random()) * (1 if state[k] < 0.5 * (LOWER + UPPER)[k] else -1)
        )
        if LOWER[k] <= far[k] <= UPPER[k]:
            assert not set(cmac.active_tiles(far)) & set(cmac.active_tiles(state))


def test_states_outside_the_box_are_clipped_to_it():
    cmac = make()
    rng = np.random.default_rng(4)
    for state in states(rng, 200, margin=2.0):
        clipped = np.clip(state, LOWER, UPPER)
        np.testing.assert_array_equal(cmac.active_tiles(state), cmac.active_tiles(clipped))
    huge = np.array([1e300, -1e300, 1e300])
    np.testing.assert_array_equal(cmac.active_tiles(huge), cmac.active_tiles([1.0, 0.0, 3.0]))
    tiles = np.concatenate([cmac.active_tiles(s) for s in states(rng, 500, margin=2.0)])
    assert tiles.min() >= 0 and tiles.max() < cmac.weights.shape[0]


def test_a_non_finite_state_is_refused():
    cmac = make()
    for bad in ([np.nan, 0.1, 2.5], [0.0, np.inf, 2.5]):
        with pytest.raises(ValueError, match="finite"):
            cmac.values(bad)
        with pytest.raises(ValueError, match="finite"):
            cmac.update(bad, 0, 1.0, 0.1)
    assert np.all(cmac.weights == 0.0)


def all_dense_keys(cmac: CMAC) -> list[tuple[int, ...]]:
    ranges = [range(cmac.n_tilings)] + [range(n) for n in cmac.n_tiles]
    return list(itertools.product(*ranges))


def hashed_rows(cmac: CMAC, keys) -> np.ndarray:
    keys = np.array(keys)
    table = cmac.hash_table
    xor = table[0, keys[:, 0]]
    for k in range(cmac.dim):
        xor = xor ^ table[k + 1, keys[:, k + 1]]
    return xor % cmac.hash_size


def train(cmac: CMAC, seed: int) -> None:
    rng = np.random.default_rng(seed)
    for state in states(rng, 2000, margin=0.1):
        cmac.update(state, int(rng.integers(4)), float(np.sin(state.sum())), 0.3)


def test_hashed_and_dense_agree_without_collisions_and_differ_with_them():
    # 4 tilings of 4 x 4 x 4 tiles: 256 keys, hashed into a million rows without a collision.
    coarse = {"n_tilings": 4, "tile_width": (UPPER - LOWER) / 3, "hash_seed": 11}
    dense = make(**{**coarse, "hash_seed": 0})
    big = make(**coarse, hash_size=2**20)
    keys = all_dense_keys(dense)
    assert len(keys) == 256
    assert len(np.unique(hashed_rows(big, keys))) == len(keys)
    small = make(**coarse, hash_size=64)
    for cmac in (dense, big, small):
        train(cmac, seed=5)
    rng = np.random.default_rng(6)
    probes = states(rng, 300)
    dense_values = np.array([dense.values(s) for s in probes])
    np.testing.assert_array_equal(np.array([big.values(s) for s in probes]), dense_values)
    assert not np.allclose(np.array([small.values(s) for s in probes]), dense_values)


def test_hashing_is_deterministic_and_travels_with_the_weights():
    a = make(hash_size=1000, hash_seed=7)
    b = make(hash_size=1000, hash_seed=7)
    c = make(hash_size=1000, hash_seed=8)
    np.testing.assert_array_equal(a.hash_table, b.hash_table)
    assert not np.array_equal(a.hash_table, c.hash_table)
    saved = a.state_dict()
    saved["hash_seed"] = np.array(12345)  # the saved table, not the seed, decides
    restored = CMAC.from_state_dict(saved)
    state = np.array([0.3, 0.2, 2.4])
    np.testing.assert_array_equal(restored.active_tiles(state), a.active_tiles(state))
    assert restored.hash_table.dtype == np.int64


def test_an_update_moves_the_estimate_by_alpha_of_the_error_spread_over_the_tilings():
    cmac = make(n_tilings=8)
    state = np.array([0.1, 0.25, 2.5])
    error = cmac.update(state, 2, target=1.0, step_size=0.5)
    assert error == 1.0
    np.testing.assert_allclose(cmac.values(state), [0.0, 0.0, 0.5, 0.0], rtol=1e-15)
    np.testing.assert_array_equal(cmac.weights[cmac.active_tiles(state), 2], 0.5 / 8)
    assert np.count_nonzero(cmac.weights) == 8


def test_initial_value_is_spread_over_the_tilings():
    cmac = make(n_tilings=8, initial_value=-2.0)
    np.testing.assert_array_equal(cmac.values([0.0, 0.1, 2.1]), [-2.0] * 4)


@pytest.mark.parametrize("hash_size", [None, 7])
def test_value_and_update_kernels_agree_with_their_twins(hash_size):
    # A 7-row table makes collisions within one state's tiles, which must add up.
    cmac = make(hash_size=hash_size)
    rng = np.random.default_rng(8)
    weights = rng.normal(size=cmac.weights.shape)
    args = cmac._arguments
    for state in states(rng, 50, margin=0.2):
        tiles = np.empty(8, dtype=np.int64)
        assert cmac_tiles(state, *args, tiles)
        out = np.empty(4)
        assert cmac_values(state, *args, weights, out)
        np.testing.assert_allclose(out, cmac_values_twin(weights, tiles), rtol=1e-13)
        expected, expected_error = cmac_update_twin(weights, tiles, 1, 0.7, 0.3)
        error = cmac_update(state, *args, weights, 1, 0.7, 0.3)
        np.testing.assert_allclose(weights, expected, rtol=1e-13, atol=1e-15)
        assert error == pytest.approx(expected_error, rel=1e-13)


@pytest.mark.parametrize(
    ("options", "field"),
    [
        ({"n_tilings": 0}, "n_tilings"),
        ({"n_tilings": 2.5}, "n_tilings"),
        ({"tile_width": -0.1}, "tile_width"),
        ({"tile_width": [0.1, 0.1]}, "tile_width"),
        ({"hash_size": 0}, "hash_size"),
        ({"initial_value": np.nan}, "initial_value"),
        ({"hash_size": 10, "hash_table": np.zeros((2, 2), dtype=np.int64)}, "hash_table"),
        ({"hash_size": 10, "hash_seed": -1}, "hash_seed"),
        ({"tile_width": 1e-4}, "hash_size"),
    ],
)
def test_bad_parameters_raise_value_error_naming_the_field(options, field):
    with pytest.raises(ValueError, match=field):
        make(**options)
