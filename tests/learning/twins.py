"""Plain-NumPy twins of the learning kernels, written from the module docstrings, not the loops."""

from __future__ import annotations

import numpy as np


def table_cell_twin(state, lower, upper, n_cells) -> int:
    """Clip to the box, take the cell of equal width, flatten in C order."""
    x = np.clip(state, lower, upper)
    cell = np.floor((x - lower) / (upper - lower) * n_cells).astype(np.int64)
    cell = np.minimum(cell, n_cells - 1)
    return int(np.ravel_multi_index(tuple(cell), tuple(n_cells)))


def cmac_tiles_twin(state, lower, upper, tile_width, n_tilings, hash_size=0, hash_table=None):
    """tiles3's geometry: tiling i displaced by i * (1, 3, 5, ...) / n_tilings of a tile."""
    dim = len(state)
    x = np.clip(state, lower, upper)
    u = (x - lower) / tile_width
    n_tiles = np.ceil((upper - lower) / tile_width).astype(np.int64) + 1
    i = np.arange(n_tilings)[:, None]
    displacement = (i * (2 * np.arange(dim) + 1)) % n_tilings / n_tilings
    coords = np.floor(u[None, :] + displacement).astype(np.int64)  # (n_tilings, dim)
    if hash_size:
        keys = np.concatenate(
            [hash_table[0, :n_tilings, None], hash_table[np.arange(1, dim + 1), coords]], axis=1
        )
        return np.bitwise_xor.reduce(keys, axis=1) % hash_size
    flat = np.ravel_multi_index(tuple(coords.T), tuple(n_tiles))
    return np.arange(n_tilings) * int(np.prod(n_tiles)) + flat


def cmac_values_twin(weights, tiles):
    return weights[tiles].sum(axis=0)


def cmac_update_twin(weights, tiles, action, target, step_size):
    """Return new weights and the error; np.add.at so that a repeated (collided) row adds twice."""
    weights = weights.copy()
    error = target - weights[tiles, action].sum()
    np.add.at(weights[:, action], tiles, step_size * error / len(tiles))
    return weights, error


def grbf_dense_twin(state, lower, upper, n_centres, widths, normalised, cutoff_widths=np.inf):
    """All features over the full grid (zero beyond the cutoff), shape (prod(n_centres),)."""
    x = np.clip(state, lower, upper)
    axes = [
        np.linspace(lo, hi, n) if n > 1 else np.array([0.5 * (lo + hi)])
        for lo, hi, n in zip(lower, upper, n_centres, strict=True)
    ]
    centres = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)
    z = (x[None, :] - centres) / widths[None, :]
    phi = np.exp(-0.5 * np.sum(z**2, axis=1))
    phi[np.any(np.abs(z) > cutoff_widths * (1 + 1e-12), axis=1)] = 0.0
    if normalised:
        phi /= phi.sum()
    return phi


def grbf_update_twin(weights, phi, action, target, step_size):
    """Normalised LMS on the dense features."""
    weights = weights.copy()
    error = target - phi @ weights[:, action]
    weights[:, action] += step_size * error * phi / (phi @ phi)
    return weights, error


def best_actions_twin(q) -> np.ndarray:
    """Every index of the maximum, in order."""
    return np.flatnonzero(q == np.max(q))


def nearest_best_twin(q, tolerance, preferred) -> int:
    """Sort the near-best indices by (distance to ``preferred``, index); take the first."""
    near = np.flatnonzero(q >= np.max(q) - tolerance)
    return int(min(near, key=lambda a: (abs(a - preferred), a)))
